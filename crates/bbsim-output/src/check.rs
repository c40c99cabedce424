//! `bbsim check`'s one-screen summary of a model (Python's `Model.check`), refusing first what a
//! drop would refuse: its setup and its size.

use std::fmt::Write as _;

use anyhow::Result;
use bbsim_core::model::rotor::{Attachment, RotorKind};
use bbsim_core::model::SpinDirection;
use bbsim_core::progress::Progress;
use bbsim_core::Model;

use crate::number::fixed;

/// The summary, and the model's warnings to show beside it (`warning: KEY: message [code]`).
pub struct Checked {
    pub text: String,
    pub warnings: Vec<String>,
}

/// The summary of `model`; `label` names it (a path, or the built-in rig). `setup(fraction)`
/// is called as the drop's setup advances (the rotor's assembly and modal reduction, the part
/// that takes time; refused first when its estimate is too large, [`crate::drop::check_setup`]).
pub fn check(model: &Model, label: &str, allow_large: bool, setup: &mut dyn FnMut(f64)) -> Result<Checked> {
    let mut warnings: Vec<String> = model.warnings.iter().map(|w| format!("warning: {w}")).collect();
    // what `run` would refuse, refused here first: the drop's setup and its size
    let record = if model.backup_bearings.is_empty() {
        None
    } else {
        let (cost, slow) = crate::drop::check_setup(model, allow_large).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
        warnings.extend(slow.map(|w| format!("warning: {w}")));
        let sim = bbsim_core::simulation::Simulation::new_with_progress(model, &mut Progress::new(setup))
            .map_err(|e| anyhow::anyhow!("{}: {e}", label))?;
        let channels = sim.channels().len();
        crate::drop::check_size(model, channels, allow_large).map_err(|e| anyhow::anyhow!("{}: {e}", label))?;
        Some((crate::drop::record_size(model, channels), channels, sim.figures(), cost))
    };
    let mut out = String::new();
    let r = &model.rotor;
    let z = r.node_positions();
    if model.backup_bearings.is_empty() {
        // a rotor alone is a model for `modes` and `campbell`, not a drop: say so first
        let _ = writeln!(
            out,
            "{label}: valid for `modes` and `campbell`; not a drop: no [[backup_bearings]] (`run`, `sweep`, \
             `campaign` and `validate` need at least one)"
        );
    } else {
        let _ = writeln!(out, "{}: valid", label);
    }
    let _ = writeln!(out, "  name         {}", model.name);
    if !model.description.is_empty() {
        let _ = writeln!(out, "  description  {}", model.description);
    }
    let kind = match r.kind {
        RotorKind::Flexible => "flexible (Timoshenko finite elements)",
        RotorKind::Rigid => "rigid",
    };
    let _ = writeln!(
        out,
        "  rotor        {kind}, spin {}",
        if model.spin_direction == SpinDirection::Cw { "clockwise" } else { "counter-clockwise" }
    );
    let _ = writeln!(
        out,
        "  shaft        {} elements{}, {} nodes, length {} mm (z = {} … {} mm)",
        r.elements.len(),
        match r.couplings.len() {
            0 => String::new(),
            1 => " and 1 coupling".to_string(),
            n => format!(" and {n} couplings"),
        },
        r.n_nodes(),
        fixed(r.length() * 1e3, 1),
        fixed(z[0] * 1e3, 1),
        fixed(z[z.len() - 1] * 1e3, 1)
    );
    let _ = writeln!(
        out,
        "  mass         {:.4} kg (shaft {:.4} kg), centre of mass at z = {:.1} mm",
        r.total_mass(),
        r.elements.iter().map(|e| e.mass()).sum::<f64>(),
        r.centre_of_mass() * 1e3
    );
    let loaded = r.elements.iter().filter(|e| e.axial_force != 0.0 || e.torque != 0.0).count();
    if loaded > 0 {
        let (p, t) =
            r.elements.iter().fold((0.0f64, 0.0f64), |(p, t), e| (p.max(e.axial_force.abs()), t.max(e.torque.abs())));
        let _ = writeln!(
            out,
            "  shaft loads  {loaded} elements under axial force or torque (largest |P| {} N, |T| {} N·m)",
            fixed(p, 0),
            fixed(t, 1)
        );
    }
    let _ = writeln!(out, "  Ip           {:.6e} kg·m²", r.polar_inertia());
    for (k, c) in r.couplings.iter().enumerate() {
        let _ = writeln!(out,
            "  coupling     {:<12} nodes {}–{} (z {:.1} mm)  m {:.4}/{:.4} kg  k {:.3e}/{:.3e} N/m  kr {:.3e}/{:.3e} N·m/rad",
            c.name.clone().unwrap_or_else(|| format!("#{k}")),
            c.node,
            c.node + 1,
            z[c.node] * 1e3,
            c.mass_left,
            c.mass_right,
            c.stiffness[0],
            c.stiffness[1],
            c.rotational_stiffness[0],
            c.rotational_stiffness[1]
        );
    }
    let _ = writeln!(out, "  disks        {}", r.disks.len());
    for d in &r.disks {
        let _ = writeln!(
            out,
            "    {:<12} node {:>3} (z {:>7.1} mm)  m {:.4} kg  Ip {:.4e}  Id {:.4e} kg·m²",
            d.name.as_deref().unwrap_or("-"),
            d.node,
            z[d.node] * 1e3,
            d.mass,
            d.polar_inertia,
            d.diametral_inertia
        );
    }
    if !r.point_masses.is_empty() {
        let _ = writeln!(out, "  point masses {}", r.point_masses.len());
    }
    let _ = writeln!(out, "  supports     {}", r.supports.len());
    for s in &r.supports {
        let k = s.stiffness(0.0);
        let c = s.damping(0.0);
        let mut table = match (s.is_speed_dependent(), s.frequencies.len()) {
            (false, _) => String::new(),
            (true, 0) => format!(", table of {} speeds", s.speeds.len()),
            (true, nf) => {
                format!(", table of {} speeds × {nf} whirl frequencies (at frequency = speed)", s.speeds.len())
            }
        };
        if s.has_added_mass() {
            let m = s.added_mass(0.0);
            table.push_str(&format!(", added mass mxx {:.3e} myy {:.3e} kg", m[0][0], m[1][1]));
        }
        let at = match s.at {
            Attachment::Node(n) => format!("node {n:>3} (z {:>7.1} mm)", z[n] * 1e3),
            Attachment::Pedestal(p) => format!("pedestal {}", r.pedestals[p].name),
        };
        let to = s.to.map(|p| format!(" → pedestal {}", r.pedestals[p].name)).unwrap_or_default();
        let _ = writeln!(
            out,
            "    {:<12} {at}{to}  kxx {:.3e} kyy {:.3e} N/m  cxx {:.3e} cyy {:.3e} N·s/m{table}",
            s.name, k[0][0], k[1][1], c[0][0], c[1][1]
        );
    }
    if !r.pedestals.is_empty() {
        let _ = writeln!(out, "  pedestals    {}", r.pedestals.len());
        for p in &r.pedestals {
            let _ = writeln!(out, "    {:<12} mass x {:.4} kg, y {:.4} kg", p.name, p.mass_x, p.mass_y);
        }
    }
    let _ = writeln!(out, "  AMBs         {}", model.ambs.len());
    for a in &model.ambs {
        let kind = match &a.model {
            bbsim_core::model::amb::AmbModel::Linear { stiffness, damping } => {
                format!("linear, k {stiffness:.3e} N/m, c {damping:.3e} N·s/m")
            }
            bbsim_core::model::amb::AmbModel::Controller(p) => format!(
                "controller, k_eff {:.3e} N/m, c {:.3e} N·s/m, max force {:.0} N",
                p.effective_stiffness(),
                p.effective_damping(),
                p.max_force()
            ),
        };
        let _ =
            writeln!(out, "    {:<12} actuator node {:>3}, sensor node {:>3}  {kind}", a.name, a.actuator, a.sensor);
    }
    let _ = writeln!(out, "  backup bearings {}", model.backup_bearings.len());
    let checks = model.race_drag_checks();
    for (i, (node, b)) in model.backup_bearings.iter().enumerate() {
        let _ = writeln!(
            out,
            "    {:<12} node {:>3} (z {:>7.1} mm)  clearance {:.1} µm  K {:.3e} N/m  C {:.3e} N·s/m  μ {}",
            b.name,
            node,
            z[*node] * 1e3,
            b.contact.clearance * 1e6,
            b.contact.stiffness,
            b.contact.damping,
            b.contact.friction
        );
        let _ = writeln!(out, "      race drag  {}", crate::describe::race_drag(&b.race_drag));
        if let Some(p) = &b.thermal {
            let c = |n: bbsim_core::thermal::Node| p.capacity[n as usize];
            use bbsim_core::thermal::Node::*;
            let growth = if p.growth.enabled {
                format!("growth α {:.3e} 1/K, K_a {:.0} N/µm", p.growth.expansion, p.growth.axial_stiffness * 1e-6)
            } else {
                "no growth".into()
            };
            let _ = writeln!(
                out,
                "      thermal    C {:.1} / {:.0} / {:.1} / {:.1} / {:.1} / {:.0} J/K (journal layer, rotor section, inner races, balls, outer races, housing); layer into rotor C/G {:.2} s; ambient {:.1} °C; {growth}",
                c(Journal),
                c(Rotor),
                c(InnerRace),
                c(Balls),
                c(OuterRace),
                c(Housing),
                c(Journal) / p.journal_rotor,
                p.ambient - bbsim_core::units::ZERO_CELSIUS,
            );
        }
        let Some(c) = checks.iter().find(|c| c.bearing == i) else { continue };
        let verdict = if c.static_load_n == 0.0 {
            "no radial gravity: only the whirl loads the contact".to_string()
        } else if c.drag_exceeds_friction() {
            "drag larger: the race cannot catch the rotor".to_string()
        } else if c.drag_torque_n_m > 0.0 {
            format!("friction {:.0}× the drag", c.friction_torque_n_m / c.drag_torque_n_m)
        } else {
            "no drag".to_string()
        };
        let _ = writeln!(out,
            "      at the drop speed (race rolling at {:.0} rpm, static load {:.1} N): drag {:.3e} N·m, μ·F·R {:.3e} N·m ({verdict})",
            c.race_speed_rad_s / bbsim_core::units::RPM,
            c.static_load_n,
            c.drag_torque_n_m,
            c.friction_torque_n_m,
        );
    }
    if let Some(c) = &model.campaign {
        let _ = writeln!(
            out,
            "  campaign     {} drops, {} s apart ({} s each; `bbsim campaign`), temperature limit {:.0} °C{}",
            c.drops,
            c.interval,
            model.event.end_time,
            c.temperature_limit - bbsim_core::units::ZERO_CELSIUS,
            c.ambient.map_or(String::new(), |a| format!(", ambient {:.1} °C", a - bbsim_core::units::ZERO_CELSIUS))
        );
        if let Some(s) = &c.spin_up {
            // the sanity number: the rotor section's rise if the loss ran for ever, L/G with G its
            // conductance to the ambient (the shaft and the surface's film, radiation linearised)
            let rise: Vec<String> = model
                .backup_bearings
                .iter()
                .filter_map(|(_, b)| {
                    let p = b.thermal.as_ref()?;
                    let r = &p.rotor_surface;
                    let radiation = 4.0 * r.emissivity * bbsim_core::thermal::params::STEFAN_BOLTZMANN * p.ambient.powi(3);
                    let g = p.rotor_shaft + (r.film + radiation) * r.area;
                    Some(format!("{} {:.0} K", b.name, s.rotor_loss / g))
                })
                .collect();
            let _ = writeln!(
                out,
                "  spin-up      {} s to the drop speed, rotor loss {} W per bearing at it (∝ ω²); \
                 held for ever it would lift each rotor section by L/G: {}",
                s.time,
                s.rotor_loss,
                rise.join(", ")
            );
        }
    }
    let at = |node: usize| crate::describe::place(model, node);
    if !model.unbalance.is_empty() {
        let _ = writeln!(out, "  unbalance    {}", model.unbalance.len());
        for u in &model.unbalance {
            let from = u.start_time.map_or(String::new(), |t| format!(", from t = {t} s (sudden)"));
            let _ = writeln!(
                out,
                "    {:<24} {:.1} g·mm at {:.2}°{from}",
                at(u.node),
                u.magnitude * 1e6,
                u.phase.to_degrees()
            );
        }
    }
    if !model.loads.is_empty() {
        let _ = writeln!(out, "  loads        {}", model.loads.len());
        for l in &model.loads {
            let _ = writeln!(out, "    {:<24} {}", at(l.node), crate::describe::load(l));
        }
    }
    if !model.runout.is_empty() {
        let _ = writeln!(out, "  run-out      {}", model.runout.len());
        for r in &model.runout {
            let _ = writeln!(out, "    {}", crate::describe::runout(model, r));
        }
    }
    let _ = writeln!(out, "  stations     {}", model.stations.len());
    for s in &model.stations {
        let _ = writeln!(out, "    {:<12} node {:>3} (z {:>7.1} mm)  {}", s.name, s.node, s.z * 1e3, s.kind);
    }
    let _ = writeln!(out, "  gravity      ({}, {}, {}) m/s²", model.gravity[0], model.gravity[1], model.gravity[2]);
    if let Some(((samples, bytes), channels, figures, cost)) = record {
        let _ = writeln!(
            out,
            "  drop setup   {} degrees of freedom: {} and {:.0} MB estimated (assembly and modal reduction)",
            cost.dof,
            crate::drop::duration(cost.seconds()),
            cost.bytes / 1e6
        );
        let _ = writeln!(
            out,
            "  drop record  {samples:.0} samples × {channels} channels ({:.1} MB of time series), {} s simulated",
            bytes / 1e6,
            model.event.end_time
        );
        let _ = writeln!(
            out,
            "  figures      {} per drop, by these names in summary.json, a sweep's columns and a calibration:",
            figures.len()
        );
        out.push_str(&crate::figures::describe(&figures));
    }
    Ok(Checked { text: out, warnings })
}
