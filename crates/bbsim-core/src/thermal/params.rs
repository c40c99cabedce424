//! The parameters of a backup bearing's thermal network ([`ThermalParams`]), their plausible
//! ranges, and the thesis rig's values, derived from the geometry of its bearings and steel data
//! ([`ThermalParams::thesis_rig`]; every one \[assumed]: the thesis measured no temperature).

use crate::plausible::{Issue, Plausible};

/// Steel (rotor and bearing steel alike, AISI 52100 / 34CrNiMo6 class): density, kg/m³.
pub const STEEL_DENSITY: f64 = 7850.0;
/// Steel: specific heat, J/(kg·K).
pub const STEEL_SPECIFIC_HEAT: f64 = 460.0;
/// Steel: thermal conductivity, W/(m·K).
pub const STEEL_CONDUCTIVITY: f64 = 45.0;
/// Steel: linear expansion coefficient, 1/K.
pub const STEEL_EXPANSION: f64 = 11.5e-6;
/// The Stefan–Boltzmann constant, W/(m²·K⁴).
pub const STEFAN_BOLTZMANN: f64 = 5.670_374_419e-8;

/// Number of nodes per bearing.
pub const NODES: usize = 6;

/// The nodes of a bearing's network, in state order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    /// The journal's surface layer, where the contact heat enters the rotor.
    Journal = 0,
    /// The rotor section under and beside the bearing.
    Rotor = 1,
    /// The inner races (rings) of the pair.
    InnerRace = 2,
    /// The balls.
    Balls = 3,
    /// The outer races.
    OuterRace = 4,
    /// The housing.
    Housing = 5,
}

impl Node {
    /// Every node, in order.
    pub const ALL: [Node; NODES] =
        [Node::Journal, Node::Rotor, Node::InnerRace, Node::Balls, Node::OuterRace, Node::Housing];

    /// Its name in channels and keys.
    pub fn key(self) -> &'static str {
        ["journal", "rotor", "inner_race", "balls", "outer_race", "housing"][self as usize]
    }
}

/// A surface of a node that loses heat to the ambient: by convection, h·A·(T − T_a), and by
/// radiation, ε·σ·A·(T⁴ − T_a⁴).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Exposed area A, m².
    pub area: f64,
    /// Film coefficient h, W/(m²·K): about 5–25 for free air, 0 in a vacuum.
    pub film: f64,
    /// Emissivity ε, 0 … 1: 0.1–0.3 for ground steel, up to 0.8 oxidised.
    pub emissivity: f64,
}

/// The lumped thermal network of one backup bearing (`docs/physics.md#thermal`): the nodes of
/// [`Node`], joined by conduction, with the rotor section and the housing losing heat to the
/// ambient. Every field's default is the thesis rig's BB1 ([`ThermalParams::thesis_rig`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalParams {
    /// Heat capacity of each node, J/K, in [`Node`] order. Rig: journal 15.3, rotor 118,
    /// inner races 34.8, balls 24.6, outer races 59.0, housing 460.
    pub capacity: [f64; NODES],
    /// Conduction from the journal's surface layer into the rotor section, W/K. Rig: 47.4
    /// (2π·k·L/ln(r/(r − t)) through the 2 mm layer).
    pub journal_rotor: f64,
    /// Conduction from the rotor section along the shaft to the rest of the rotor, taken at
    /// ambient, W/K. Rig: 0.84 (2·k·πr²/(L_s/2), both ends of the 100 mm section).
    pub rotor_shaft: f64,
    /// Conduction from the inner races to the balls (the ball–raceway contacts), W/K. Rig: 1.0.
    pub inner_race_balls: f64,
    /// Conduction from the balls to the outer races, W/K. Rig: 1.0.
    pub balls_outer_race: f64,
    /// Conduction from the outer races into the housing (the fit), W/K. Rig: 9.8 (a contact
    /// conductance of 2 000 W/(m²·K) over the outer rings' cylinder, π·52 mm·30 mm).
    pub outer_race_housing: f64,
    /// Conduction from the housing into the machine frame, taken at ambient, W/K. Rig: 1.0.
    pub housing_frame: f64,
    /// The rotor section's surface to the ambient. Rig: 7.7e-3 m² (2π·r·L_s), film 20
    /// W/(m²·K) (a turning shaft in air), emissivity 0.
    pub rotor_surface: Surface,
    /// The housing's surface to the ambient. Rig: 0.02 m², film 10 W/(m²·K) (free convection),
    /// emissivity 0.
    pub housing_surface: Surface,
    /// Share of the contact's heat (friction and damping) that goes into the journal, the rest
    /// into the inner race: the effusivity partition e_j/(e_j + e_r), e = √(k·ρ·c) (Charron's
    /// law for two bodies in sliding contact). Rig: 0.5 (steel on steel).
    pub journal_share: f64,
    /// Share of the race drag's heat (the balls rolling and spinning, the lubricant) that goes
    /// into the inner races, the rest into the balls. Rig: 0.5.
    pub race_drag_share: f64,
    /// Ambient temperature T_a, K, at which the model's clearance and preload hold. Rig: 293.15
    /// (20 °C).
    pub ambient: f64,
    /// Temperature of each node at the start of the run (in [`Node`] order), K: the model
    /// file's `initial` sets every node; a campaign carries each node's from the drop before.
    /// Rig: the ambient.
    pub initial: [f64; NODES],
    /// The thermal growth of the journal and the races ([`Growth`]).
    pub growth: Growth,
}

/// One degree, rad.
const DEGREE: f64 = std::f64::consts::PI / 180.0;

/// Thermal growth (`docs/physics.md#thermal-growth`): the journal and the inner races expand by
/// α·ΔT·r, which changes the clearance the contact law sees, Δc = α·((R_j + c)·ΔT_I − R_j·ΔT_j)
/// with ΔT_j = s·ΔT_J + (1 − s)·ΔT_R the journal's mean and R_j + c the inner race's bore; and the rings and balls of the
/// angular-contact pair by α·ΔT, which changes its preload, ΔF = K_a·α·(r_i·ΔT_I + D_w·ΔT_B −
/// r_o·ΔT_O)/tan β, and with it the Palmgren drag (3.18). ΔT from the ambient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Growth {
    /// Whether the growth acts on the drop. Default true.
    pub enabled: bool,
    /// Linear expansion coefficient α, 1/K. Rig: 11.5e-6 (steel).
    pub expansion: f64,
    /// The surface layer's share s of the journal's cross-section (the rest is the rotor
    /// section's node), for its mean temperature. Rig: 0.30 (the 2 mm layer of a 12.21 mm
    /// journal, 1 − (10.21/12.21)²).
    pub layer_share: f64,
    /// Inner raceway radius r_i, m. Rig: 15.28 mm ((d_m − D_w)/2).
    pub inner_raceway_radius: f64,
    /// Outer raceway radius r_o, m. Rig: 23.22 mm ((d_m + D_w)/2).
    pub outer_raceway_radius: f64,
    /// Ball diameter D_w, m. Rig: 7.938 mm (5/16 in).
    pub ball_diameter: f64,
    /// Contact angle β, rad. Rig: 40° (the 7205 B series).
    pub contact_angle: f64,
    /// Axial stiffness K_a of the preloaded pair, N/m. Rig: 3e7 (30 N/µm \[assumed]: a
    /// light-preloaded 7205 pair at 100 N).
    pub axial_stiffness: f64,
}

/// The bearing pair's geometry the rig values are derived from ([`ThermalParams::from_geometry`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairGeometry {
    /// Journal (rotor) radius r at the bearing, m.
    pub journal_radius: f64,
    /// Bore d, m.
    pub bore: f64,
    /// Outer diameter D, m.
    pub outer_diameter: f64,
    /// Width B of one bearing, m (two per pair).
    pub width: f64,
    /// Pitch diameter d_m, m.
    pub pitch_diameter: f64,
    /// Ball diameter D_w, m.
    pub ball_diameter: f64,
    /// Balls per bearing.
    pub balls: u32,
    /// Thickness of the journal's surface layer t, m: the depth heat diffuses into in a drop's
    /// time τ, t ≈ √(κ·τ) (κ = k/(ρ·c) = 1.25e-5 m²/s; 2 mm for τ = 0.32 s).
    pub layer: f64,
    /// Length L_s of the rotor section lumped with the journal, m.
    pub section_length: f64,
    /// Housing mass, kg.
    pub housing_mass: f64,
}

impl PairGeometry {
    /// The thesis rig: two back-to-back 7205 angular-contact bearings per side (§4.1, 25 mm
    /// bore, 52 mm outer diameter, 15 mm wide; d_m 38.5 mm as in its Palmgren drag; 13 balls
    /// of 5/16 in \[assumed: the catalogue's 7205]); a 2 mm layer, a 100 mm section and a 1 kg
    /// housing \[assumed].
    pub fn thesis_rig(journal_radius: f64) -> Self {
        PairGeometry {
            journal_radius,
            bore: 25e-3,
            outer_diameter: 52e-3,
            width: 15e-3,
            pitch_diameter: 38.5e-3,
            ball_diameter: 7.938e-3,
            balls: 13,
            layer: 2e-3,
            section_length: 0.1,
            housing_mass: 1.0,
        }
    }
}

impl PairGeometry {
    /// The problems of the geometry, by key (relative to the `pair` table): every length
    /// positive, the rings' radii in order (journal ≤ bore/2 < pitch circle ± ball < outer
    /// diameter/2), the layer inside the journal.
    pub fn validate(&self) -> Vec<crate::plausible::Issue> {
        use crate::plausible::Issue;
        let mut out = Vec::new();
        for (key, v) in [
            ("bore", self.bore),
            ("outer_diameter", self.outer_diameter),
            ("width", self.width),
            ("pitch_diameter", self.pitch_diameter),
            ("ball_diameter", self.ball_diameter),
            ("layer", self.layer),
            ("section_length", self.section_length),
            ("housing_mass", self.housing_mass),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                out.push(Issue::error(key, "expected a positive value"));
            }
        }
        if !out.is_empty() {
            return out;
        }
        let (inner, outer) = (0.5 * (self.pitch_diameter - self.ball_diameter), 0.5 * (self.pitch_diameter + self.ball_diameter));
        if !(0.5 * self.bore < inner && outer < 0.5 * self.outer_diameter) {
            out.push(Issue::error(
                "pitch_diameter",
                format!(
                    "expected the ball circle between the bore and the outer diameter: raceways at {:.2} mm and {:.2} mm, \
                     bore {:.2} mm and outer diameter {:.2} mm",
                    2e3 * inner,
                    2e3 * outer,
                    1e3 * self.bore,
                    1e3 * self.outer_diameter
                ),
            ));
        }
        if self.layer >= self.journal_radius {
            out.push(Issue::error("layer", format!("expected a layer thinner than the journal radius {:.2} mm", 1e3 * self.journal_radius)));
        }
        out
    }
}

impl Default for ThermalParams {
    fn default() -> Self {
        ThermalParams::thesis_rig(crate::contact::ContactParams::default().journal_radius)
    }
}

impl ThermalParams {
    /// The thesis rig's network for a journal of radius `journal_radius` (m), from
    /// [`PairGeometry::thesis_rig`].
    pub fn thesis_rig(journal_radius: f64) -> Self {
        ThermalParams::from_geometry(&PairGeometry::thesis_rig(journal_radius))
    }

    /// A network from the pair's geometry and steel data: each ring's capacity ρ·c·V from its
    /// cross-section (the rings' raceway shoulders 0.8 mm beyond the ball circle), the layer's
    /// radial conduction, the section's axial conduction; the ball–raceway, fit and frame
    /// conductances, films and shares as documented on [`ThermalParams`]'s fields.
    pub fn from_geometry(g: &PairGeometry) -> Self {
        use std::f64::consts::PI;
        let rho_c = STEEL_DENSITY * STEEL_SPECIFIC_HEAT;
        let k = STEEL_CONDUCTIVITY;
        let length = 2.0 * g.width;
        let (r, t) = (g.journal_radius, g.layer);
        let core = (r - t).max(0.0);
        let shoulder = 0.8e-3;
        let inner_out = 0.5 * (g.pitch_diameter - g.ball_diameter) + shoulder;
        let outer_in = 0.5 * (g.pitch_diameter + g.ball_diameter) - shoulder;
        let ring = |r_in: f64, r_out: f64| rho_c * PI * (r_out * r_out - r_in * r_in) * length;
        let mut capacity = [0.0; NODES];
        capacity[Node::Journal as usize] = ring(core, r);
        capacity[Node::Rotor as usize] = rho_c * PI * core * core * g.section_length;
        capacity[Node::InnerRace as usize] = ring(0.5 * g.bore, inner_out);
        capacity[Node::Balls as usize] = rho_c * f64::from(2 * g.balls) * PI / 6.0 * g.ball_diameter.powi(3);
        capacity[Node::OuterRace as usize] = ring(outer_in, 0.5 * g.outer_diameter);
        capacity[Node::Housing as usize] = STEEL_SPECIFIC_HEAT * g.housing_mass;
        let ambient = 293.15;
        ThermalParams {
            capacity,
            journal_rotor: 2.0 * PI * k * length / (r / core.max(1e-9)).ln(),
            rotor_shaft: 2.0 * k * PI * r * r / (0.5 * g.section_length),
            inner_race_balls: 1.0,
            balls_outer_race: 1.0,
            outer_race_housing: 2000.0 * PI * g.outer_diameter * length,
            housing_frame: 1.0,
            rotor_surface: Surface { area: 2.0 * PI * r * g.section_length, film: 20.0, emissivity: 0.0 },
            housing_surface: Surface { area: 0.02, film: 10.0, emissivity: 0.0 },
            journal_share: 0.5,
            race_drag_share: 0.5,
            ambient,
            initial: [ambient; NODES],
            growth: Growth {
                enabled: true,
                expansion: STEEL_EXPANSION,
                layer_share: 1.0 - (core / r).powi(2),
                inner_raceway_radius: 0.5 * (g.pitch_diameter - g.ball_diameter),
                outer_raceway_radius: 0.5 * (g.pitch_diameter + g.ball_diameter),
                ball_diameter: g.ball_diameter,
                contact_angle: 40.0 * DEGREE,
                axial_stiffness: 3e7,
            },
        }
    }

    /// Heat capacity of a node: 1e-3 … 1e7 J/K; typically 0.1 J/K (a small ball set) … 1e5
    /// J/K (a large housing).
    pub const CAPACITY: Plausible =
        Plausible { what: "a heat capacity", unit: ("J/K", 1.0), min: 1e-3, max: 1e7, typical: (0.1, 1e5) };
    /// Conductance: 0 … 1e6 W/K; typically 1e-3 … 1e4 W/K.
    pub const CONDUCTANCE: Plausible =
        Plausible { what: "a thermal conductance", unit: ("W/K", 1.0), min: 0.0, max: 1e6, typical: (1e-3, 1e4) };
    /// Temperature: 1 K … 2 000 K (steel melts at 1 700 K); typically 200 … 500 K.
    pub const TEMPERATURE: Plausible =
        Plausible { what: "a temperature", unit: ("K", 1.0), min: 1.0, max: 2000.0, typical: (200.0, 500.0) };
    /// Film coefficient: 0 … 1e5 W/(m²·K); typically up to 1e3 (forced air; water is 1e3–1e4).
    pub const FILM: Plausible =
        Plausible { what: "a film coefficient", unit: ("W/m^2/K", 1.0), min: 0.0, max: 1e5, typical: (0.0, 1e3) };
    /// Surface area: 0 … 100 m²; typically up to 1 m².
    pub const AREA: Plausible =
        Plausible { what: "an area", unit: ("m^2", 1.0), min: 0.0, max: 100.0, typical: (0.0, 1.0) };
    /// Expansion coefficient: 0 … 1e-4 1/K; typically 1e-6 (ceramics) … 3e-5 (aluminium).
    pub const EXPANSION: Plausible =
        Plausible { what: "an expansion coefficient", unit: ("1/K", 1.0), min: 0.0, max: 1e-4, typical: (1e-6, 3e-5) };
    /// Axial stiffness of a preloaded pair: 0 … 1e10 N/m; typically 1e6 … 1e9 N/m.
    pub const AXIAL_STIFFNESS: Plausible =
        Plausible { what: "an axial stiffness", unit: ("N/m", 1.0), min: 0.0, max: 1e10, typical: (1e6, 1e9) };
    /// Contact angle: 1° … 89° (an angular-contact bearing: 15° … 40°).
    pub const CONTACT_ANGLE: Plausible = Plausible {
        what: "a contact angle",
        unit: ("deg", DEGREE),
        min: DEGREE,
        max: 89.0 * DEGREE,
        typical: (15.0 * DEGREE, 40.0 * DEGREE),
    };
    /// A share or an emissivity: 0 … 1.
    pub const FRACTION: Plausible =
        Plausible { what: "a fraction", unit: ("", 1.0), min: 0.0, max: 1.0, typical: (0.0, 1.0) };

    /// What is impossible (errors) or unusual (warnings), per key as in the model file's
    /// `thermal` table.
    pub fn validate(&self) -> Vec<Issue> {
        const CAPACITY_KEYS: [&str; NODES] = [
            "capacity.journal",
            "capacity.rotor",
            "capacity.inner_race",
            "capacity.balls",
            "capacity.outer_race",
            "capacity.housing",
        ];
        let mut checks: Vec<(&'static str, Plausible, f64)> =
            CAPACITY_KEYS.iter().zip(self.capacity).map(|(k, c)| (*k, Self::CAPACITY, c)).collect();
        checks.extend([
            ("conductance.journal_rotor", Self::CONDUCTANCE, self.journal_rotor),
            ("conductance.rotor_shaft", Self::CONDUCTANCE, self.rotor_shaft),
            ("conductance.inner_race_balls", Self::CONDUCTANCE, self.inner_race_balls),
            ("conductance.balls_outer_race", Self::CONDUCTANCE, self.balls_outer_race),
            ("conductance.outer_race_housing", Self::CONDUCTANCE, self.outer_race_housing),
            ("conductance.housing_frame", Self::CONDUCTANCE, self.housing_frame),
            ("rotor_surface.area", Self::AREA, self.rotor_surface.area),
            ("rotor_surface.film", Self::FILM, self.rotor_surface.film),
            ("rotor_surface.emissivity", Self::FRACTION, self.rotor_surface.emissivity),
            ("housing_surface.area", Self::AREA, self.housing_surface.area),
            ("housing_surface.film", Self::FILM, self.housing_surface.film),
            ("housing_surface.emissivity", Self::FRACTION, self.housing_surface.emissivity),
            ("journal_share", Self::FRACTION, self.journal_share),
            ("race_drag_share", Self::FRACTION, self.race_drag_share),
            ("ambient", Self::TEMPERATURE, self.ambient),
            ("growth.expansion", Self::EXPANSION, self.growth.expansion),
            ("growth.layer_share", Self::FRACTION, self.growth.layer_share),
            ("growth.axial_stiffness", Self::AXIAL_STIFFNESS, self.growth.axial_stiffness),
            ("growth.contact_angle", Self::CONTACT_ANGLE, self.growth.contact_angle),
        ]);
        // by default the ambient, checked there
        if let Some(&t) = self.initial.iter().find(|t| **t != self.ambient) {
            checks.push(("initial", Self::TEMPERATURE, t));
        }
        checks.into_iter().filter_map(|(key, p, v)| p.check(key, v)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rig's values as the field docs state them (to the digits written there), and
    /// sane: the layer's diffusion time C_j/G_jr equals t²/κ's order (0.32 s), so the lumped
    /// layer drains as the conduction it stands for does.
    #[test]
    fn rig_values_are_the_documented_ones() {
        let p = ThermalParams::thesis_rig(12.21e-3);
        let c = p.capacity;
        let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * b;
        for (got, doc) in c.iter().zip([15.3, 118.0, 34.8, 24.6, 59.0, 460.0]) {
            assert!(close(*got, doc, 0.01), "capacity {got} against the documented {doc}");
        }
        assert!(close(p.journal_rotor, 47.4, 0.01), "{}", p.journal_rotor);
        assert!(close(p.rotor_shaft, 0.84, 0.01), "{}", p.rotor_shaft);
        assert!(close(p.outer_race_housing, 9.8, 0.01), "{}", p.outer_race_housing);
        assert!(close(p.rotor_surface.area, 7.7e-3, 0.01), "{}", p.rotor_surface.area);
        let tau = c[Node::Journal as usize] / p.journal_rotor;
        let kappa = STEEL_CONDUCTIVITY / (STEEL_DENSITY * STEEL_SPECIFIC_HEAT);
        let diffusion = 2e-3f64.powi(2) / kappa;
        assert!(tau > 0.5 * diffusion && tau < 2.0 * diffusion, "τ {tau} s against t²/κ {diffusion} s");
        assert!(p.validate().is_empty(), "{:?}", p.validate());
    }

    #[test]
    fn validate_names_the_key() {
        let mut p = ThermalParams::default();
        p.capacity[Node::Balls as usize] = -1.0;
        p.journal_share = 1.5;
        let keys: Vec<_> = p.validate().into_iter().filter(|i| !i.warning).map(|i| i.key).collect();
        assert_eq!(keys, ["capacity.balls", "journal_share"]);
    }
}
