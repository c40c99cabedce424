//! Campaigns of repeated drops (issue 24): the heat carried from drop to drop against the
//! geometric series of a linear network, an interval of zero as one long record, the
//! temperature limit, and the `[campaign]` keys.

use bbsim_core::campaign::{Campaign, CampaignDrop, CampaignParams, SpinUp};
use bbsim_core::io::overrides::apply_overrides;
use bbsim_core::io::parse_model;
use bbsim_core::thermal::Node;
use bbsim_core::units::ZERO_CELSIUS;

/// The rig's drop cut at 1.3 s (0.3 s in the bearings), BB1 with a network whose journal
/// layer takes all the contact's heat and is welded to the rotor section (G 1 000 W/K, 65×
/// the rig's 47.4: the two act as one node), no growth (every drop the same), plus `sets`.
fn rig(sets: &[&str]) -> bbsim_core::Model {
    let mut all = vec![
        "event.end_time=\"1.3 s\"".to_string(),
        "backup_bearings[0].thermal={ growth = false, journal_share = 1, conductance = { journal_rotor = \"1000 W/K\" } }"
            .to_string(),
    ];
    all.extend(sets.iter().map(|s| s.to_string()));
    parse_model(&apply_overrides(bbsim_core::THESIS_RIG_TOML, &all).unwrap(), "rig").unwrap()
}

fn drops(c: &Campaign) -> Vec<CampaignDrop> {
    let mut out = Vec::new();
    c.run((0, c.initial_state()), |_, _, _| {}, || false, |d| {
        out.push(d);
        true
    })
    .unwrap();
    out
}

/// The capacity-weighted mean of the journal layer and the rotor section of BB1, K.
fn journal_rotor_mean(m: &bbsim_core::Model, t: &[f64; 6]) -> f64 {
    let p = m.backup_bearings[0].1.thermal.as_ref().unwrap();
    let (cj, cr) = (p.capacity[Node::Journal as usize], p.capacity[Node::Rotor as usize]);
    (cj * t[Node::Journal as usize] + cr * t[Node::Rotor as usize]) / (cj + cr)
}

/// Every drop the same heat Q into one node of capacity C that loses G·(T − T_a): linear and
/// periodic, so the end-of-drop rise after N drops is ΔT₁·(1 − rᴺ)/(1 − r), r = e^(−P/τ), with
/// τ = C/G and P the period (the drop's 1.3 s and the interval). The journal layer and the
/// rotor section, welded, are that node (C 133 J/K; G = the rotor's 0.84 W/K along the shaft
/// and 0.15 W/K of film: τ = 134 s). Measured: 3.5e-6 of the rise at the fifth drop, growing
/// by 1e-6 a drop (the weld is not perfect: G/G_JR = 1e-3 of the slow mode is unmixed, and the
/// network's own steps): held to 2e-5.
#[test]
fn the_heat_of_repeated_drops_follows_the_geometric_series() {
    let model = rig(&[]);
    let params = CampaignParams { drops: 5, interval: 20.0, ..CampaignParams::default() };
    let c = Campaign::new(&model, params).unwrap();
    let d = drops(&c);
    assert_eq!(d.len(), 5);
    let p = model.backup_bearings[0].1.thermal.as_ref().unwrap();
    let (cj, cr) = (p.capacity[Node::Journal as usize], p.capacity[Node::Rotor as usize]);
    let g = p.rotor_shaft + p.rotor_surface.film * p.rotor_surface.area;
    let tau = (cj + cr) / g;
    let r = (-(1.3 + 20.0) / tau).exp();
    let rise = |d: &CampaignDrop| journal_rotor_mean(&model, &d.end.bearings[0].unwrap()) - p.ambient;
    let first = rise(&d[0]);
    assert!(first > 1e-3, "the first drop warms the journal by {first} K");
    for (n, d) in d.iter().enumerate() {
        let want = first * (1.0 - r.powi(n as i32 + 1)) / (1.0 - r);
        assert!((rise(d) - want).abs() < 2e-5 * want, "drop {n}: rise {} K against {want} K", rise(d));
        assert!((d.start_s - n as f64 * 21.3).abs() < 1e-9);
    }
    // every drop takes the same heat: the drop does not depend on the temperatures without growth
    let heat: Vec<f64> = d.iter().map(|d| d.summary.figures().value("bb1_heat_j").unwrap()).collect();
    assert!(heat.iter().all(|h| h.to_bits() == heat[0].to_bits()), "{heat:?}");
}

/// With no interval a campaign is one long record: each drop starts from the temperatures
/// the drop before ended at, bit for bit; with an interval the state cools towards the ambient.
#[test]
fn an_interval_of_zero_carries_the_state_as_it_is() {
    let model = rig(&[]);
    let c = Campaign::new(&model, CampaignParams { drops: 3, interval: 0.0, ..CampaignParams::default() }).unwrap();
    let d = drops(&c);
    for w in d.windows(2) {
        assert_eq!(w[1].start, w[0].end);
    }
    let warm = d[2].end.bearings[0].unwrap();
    let cooled = Campaign::new(&model, CampaignParams { interval: 3600.0, ..CampaignParams::default() })
        .unwrap()
        .cool(&d[2].end, Campaign::speeds(&d[2].summary.figures()))
        .bearings[0]
        .unwrap();
    let ta = model.backup_bearings[0].1.thermal.as_ref().unwrap().ambient;
    for i in 0..6 {
        assert!(cooled[i] - ta < warm[i] - ta || warm[i] == ta, "node {i}: {} K after an hour from {}", cooled[i], warm[i]);
        // not below it by more than the cooling's tolerance (1e-10 of 293 K, 3e-8 K)
        assert!(cooled[i] >= ta - 1e-7, "node {i}: {} K below the ambient", ta - cooled[i]);
    }
    // the bearing without a network carries nothing
    assert!(d[0].end.bearings[1].is_none());
}

/// The rotor's losses between drops: with every loss of the network to the ambient cut, the heat
/// the interval leaves in it, Σ C·ΔT, is the ramp's closed form L·[t_s·(ω₀² + ω₀Ω + Ω²)/(3Ω²)
/// + (interval − t_s)]; on the rig's network the rotor section and the journal layer it feeds
/// come out warmer than without the losses, the races not (they are clear of the rotor).
#[test]
fn the_spin_up_heats_the_rotor_sections_by_its_closed_form() {
    let mut model = rig(&[]);
    let spin = SpinUp { time: 120.0, rotor_loss: 80.0 };
    let params = CampaignParams { interval: 600.0, spin_up: Some(spin.clone()), ..CampaignParams::default() };
    let c = Campaign::new(&model, params.clone()).unwrap();
    let d = drops(&Campaign::new(&model, CampaignParams { drops: 1, ..params.clone() }).unwrap()).remove(0);
    let speeds = Campaign::speeds(&d.summary.figures());
    assert!(speeds.0 < speeds.1 && speeds.0 > 0.5 * speeds.1, "the rig's drop slows the rotor: {speeds:?}");
    let warm = c.cool(&d.end, speeds).bearings[0].unwrap();
    let cold = Campaign::new(&model, CampaignParams { spin_up: None, ..params.clone() }).unwrap().cool(&d.end, speeds).bearings[0]
        .unwrap();
    for n in [Node::Rotor, Node::Journal] {
        assert!(warm[n as usize] > cold[n as usize] + 0.1, "{n:?}: {} against {} K", warm[n as usize], cold[n as usize]);
    }
    // the network's losses cut: all of the rotor's heat stays
    let p = model.backup_bearings[0].1.thermal.as_mut().unwrap();
    p.rotor_shaft = 0.0;
    p.housing_frame = 0.0;
    p.rotor_surface.film = 0.0;
    p.rotor_surface.emissivity = 0.0;
    p.housing_surface.film = 0.0;
    p.housing_surface.emissivity = 0.0;
    let p = p.clone();
    let closed = Campaign::new(&model, params).unwrap();
    let after = closed.cool(&d.end, speeds).bearings[0].unwrap();
    let before = d.end.bearings[0].unwrap();
    let stored: f64 = (0..6).map(|i| p.capacity[i] * (after[i] - before[i])).sum();
    let expected = spin.heat(600.0, speeds.0, speeds.1);
    assert!(expected > 80.0 * 480.0 && expected < 80.0 * 600.0, "{expected} J");
    // Dopri5 to 1e-10 relative on ~300 K states, ×Σ C (~1.4 kJ/K on the rig): ~5e-5 J
    assert!((stored - expected).abs() < 1e-4, "stored {stored} J against the closed form {expected} J");
}

/// The first drop whose journal layer or inner race passes the limit is named, with its peak.
#[test]
fn the_temperature_limit_names_the_drop_and_the_part() {
    let model = rig(&[]);
    let limit = 20.0 + ZERO_CELSIUS + 1e-3;
    let c = Campaign::new(&model, CampaignParams { drops: 1, temperature_limit: limit, ..CampaignParams::default() })
        .unwrap();
    let d = drops(&c);
    let passed = c.limit_passed(&d[0]).expect("the journal warms by more than 1 mK");
    assert_eq!((passed.drop, passed.bearing.as_str(), passed.part), (0, "bb1", "journal"));
    let peak = d[0].summary.figures().value("bb1_max_journal_temp_c").unwrap() + ZERO_CELSIUS;
    assert_eq!(passed.temperature, peak);
    let c = Campaign::new(&model, CampaignParams { drops: 1, ..CampaignParams::default() }).unwrap();
    assert!(c.limit_passed(&d[0]).is_none(), "150 °C is far off");
}

/// The `[campaign]` table: its keys read with their units, each problem at its key path, and a
/// campaign without any network refused at `campaign`.
#[test]
fn campaign_keys_are_read_and_checked() {
    let with = |table: &str| {
        apply_overrides(
            bbsim_core::THESIS_RIG_TOML,
            &["backup_bearings[0].thermal=\"thesis\"".into(), format!("campaign={table}")],
        )
        .unwrap()
    };
    let m = parse_model(&with("{ drops = 4, interval = \"2 min\", ambient = \"30 °C\", temperature_limit = \"120 °C\" }"), "c")
        .unwrap();
    let c = m.campaign.clone().unwrap();
    assert_eq!(c.drops, 4);
    assert!((c.interval - 120.0).abs() < 1e-12 && (c.ambient.unwrap() - 303.15).abs() < 1e-9);
    assert!((c.temperature_limit - 393.15).abs() < 1e-9);
    assert_eq!(parse_model(&with("{}"), "c").unwrap().campaign, Some(CampaignParams::default()));
    let spin = parse_model(&with("{ spin_up = { time = \"90 s\", rotor_loss = \"0.2 kW\" } }"), "c").unwrap();
    assert_eq!(spin.campaign.unwrap().spin_up, Some(SpinUp { time: 90.0, rotor_loss: 200.0 }));
    for (bad, path, says) in [
        ("{ drops = 0 }", "campaign.drops", "1 to 10000 drops"),
        ("{ drops = 1000000000 }", "campaign.drops", "1 to 10000 drops"),
        ("{ drops = 2.5 }", "campaign.drops", "integer"),
        ("{ interval = \"10 m\" }", "campaign.interval", "time"),
        ("{ interval = \"-1 s\" }", "campaign.interval", "interval"),
        ("{ temperature_limit = \"5000 K\" }", "campaign.temperature_limit", "temperature"),
        ("{ ambient = \"hot\" }", "campaign.ambient", "temperature"),
        ("{ drop = 3 }", "campaign.drop", "drops"),
        ("{ interval = \"1 min\", spin_up = { time = \"2 min\" } }", "campaign.spin_up.time", "at most the interval"),
        ("{ spin_up = { rotor_loss = \"-5 W\" } }", "campaign.spin_up.rotor_loss", "rotor loss"),
        ("{ spin_up = { rotor_loss = \"5 N\" } }", "campaign.spin_up.rotor_loss", "power"),
        ("{ spin_up = { tme = \"5 s\" } }", "campaign.spin_up.tme", "time"),
        ("{ spin_up = 5 }", "campaign.spin_up", "table"),
    ] {
        let text = parse_model(&with(bad), "c").expect_err(bad).to_string();
        assert!(text.contains(path) && text.contains(says), "{bad}: {text}");
    }
    let none = apply_overrides(bbsim_core::THESIS_RIG_TOML, &["campaign={ drops = 2 }".into()]).unwrap();
    let text = parse_model(&none, "c").expect_err("no network").to_string();
    assert!(text.contains("campaign") && text.contains("thermal"), "{text}");
}
