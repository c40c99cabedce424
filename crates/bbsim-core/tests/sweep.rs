//! Sweep files: parsing and checking before any run, and the designs' expansion.

use bbsim_core::sweep::{expand, Design, SweepSpec};

fn spec(text: &str) -> Result<SweepSpec, Vec<bbsim_core::sweep::SweepError>> {
    SweepSpec::parse(text, |b| {
        if b == "thesis_rig" {
            Ok((bbsim_core::THESIS_RIG_TOML.to_string(), "thesis_rig".to_string(), None))
        } else {
            Err(format!("{b}: no such model"))
        }
    })
}

const HEAD: &str = "version = 1\nname = \"t\"\nbase = \"thesis_rig\"\n";

#[test]
fn grid_is_the_full_factorial_first_axis_slowest() {
    let s = spec(&format!(
        "{HEAD}[[axes]]\nkey = \"event.drop_speed\"\nvalues = [\"2692 rpm\", \"4119 rpm\", \"5543 rpm\"]\n\
         [[axes]]\nkeys = [\"backup_bearings[0].stiffness\", \"backup_bearings[1].stiffness\"]\nname = \"k\"\n\
         from = \"1e7 N/m\"\nto = \"1e9 N/m\"\nsteps = 3\nscale = \"log\"\n"
    ))
    .unwrap();
    let runs = expand(&s);
    assert_eq!(runs.len(), 9);
    assert_eq!(runs[0].params, vec![2692.0, 1e7]);
    assert_eq!(runs[1].params, vec![2692.0, 1e8]);
    assert_eq!(runs[8].params, vec![5543.0, 1e9]);
    // log spacing (from·(to/from)^u: the decade midpoint exact), the ends exact; both bearings
    // set by the two-key axis
    assert_eq!(
        runs[4].sets,
        vec![
            "event.drop_speed=\"4119 rpm\"".to_string(),
            "backup_bearings[0].stiffness=\"100000000.0 N/m\"".to_string(),
            "backup_bearings[1].stiffness=\"100000000.0 N/m\"".to_string()
        ]
    );
}

#[test]
fn factors_multiply_the_base_value() {
    let s = spec(&format!("{HEAD}[[axes]]\nkey = \"backup_bearings[0].friction\"\nfactors = [0.5, 1, 2]\n")).unwrap();
    let runs = expand(&s);
    assert_eq!(runs.iter().map(|r| r.params[0]).collect::<Vec<_>>(), vec![0.5, 1.0, 2.0]);
    assert_eq!(runs[2].sets, vec!["backup_bearings[0].friction=0.408".to_string()]);
    let s = spec(&format!("{HEAD}[[axes]]\nkey = \"backup_bearings[0].race_inertia\"\nfactors = [2]\n")).unwrap();
    assert_eq!(expand(&s)[0].sets, vec!["backup_bearings[0].race_inertia=\"3.4e-5 kg*m^2\"".to_string()]);
    // several keys: each scales from its own base (the rig's unbalance planes as applied, 110.1
    // and 79.5 g·mm since its chapter-4 calibration, 163 and 128 g·mm before; as
    // examples/sweeps/unbalance.toml sets them)
    let s = spec(&format!(
        "{HEAD}[[axes]]\nkeys = [\"unbalance[0].magnitude\", \"unbalance[1].magnitude\"]\nfactors = [2]\n"
    ))
    .unwrap();
    assert_eq!(
        expand(&s)[0].sets,
        vec!["unbalance[0].magnitude=\"220.2 g*mm\"".to_string(), "unbalance[1].magnitude=\"159.0 g*mm\"".to_string()]
    );
}

/// Latin hypercube: every axis uses each of its n strata exactly once; the same seed gives
/// the same design, another seed another one.
#[test]
fn latin_hypercube_strata_and_seeds() {
    let text = |seed: u64| {
        format!(
            "{HEAD}[design]\nkind = \"latin_hypercube\"\nsamples = 20\nseed = {seed}\n\
             [[axes]]\nkey = \"backup_bearings[0].damping\"\nfrom = \"500 N*s/m\"\nto = \"4500 N*s/m\"\n\
             [[axes]]\nkey = \"backup_bearings[0].friction\"\nfrom = 0.1\nto = 0.3\n"
        )
    };
    let s = spec(&text(7)).unwrap();
    assert_eq!(s.design, Design::LatinHypercube { samples: 20, seed: 7 });
    let runs = expand(&s);
    assert_eq!(runs.len(), 20);
    for (a, (lo, hi)) in [(500.0, 4500.0), (0.1, 0.3)].iter().enumerate() {
        let mut strata: Vec<usize> = runs.iter().map(|r| ((r.params[a] - lo) / (hi - lo) * 20.0) as usize).collect();
        strata.sort();
        assert_eq!(strata, (0..20).collect::<Vec<_>>(), "axis {a}");
    }
    assert_eq!(expand(&spec(&text(7)).unwrap()), runs);
    assert_ne!(expand(&spec(&text(8)).unwrap()), runs);
    // Monte Carlo: inside the range, reproducible
    let mc = text(3).replace("latin_hypercube", "monte_carlo");
    let r1 = expand(&spec(&mc).unwrap());
    assert!(r1.iter().all(|r| (500.0..=4500.0).contains(&r.params[0]) && (0.1..=0.3).contains(&r.params[1])));
    assert_eq!(r1, expand(&spec(&mc).unwrap()));
}

/// Parameter errors are found before any run: an unknown key, a wrong unit, an empty axis, a
/// bad design; each names the axis and what was expected.
#[test]
fn parameter_errors_before_any_run() {
    let cases = [
        ("[[axes]]\nkey = \"backup_bearings[0].stifness\"\nvalues = [\"1e8 N/m\"]\n", "stifness"),
        ("[[axes]]\nkey = \"backup_bearings[0].stiffness\"\nvalues = [\"1e8 N\"]\n", "axes[0]"),
        ("[[axes]]\nkey = \"backup_bearings[0].stiffness\"\nvalues = []\n", "empty axis"),
        ("[[axes]]\nkey = \"backup_bearings[5].stiffness\"\nvalues = [\"1e8 N/m\"]\n", "backup_bearings[5]"),
        (
            "[[axes]]\nkey = \"backup_bearings[0].stiffness\"\nfrom = \"1e7 N/m\"\nto = \"1e9 kN/m\"\nsteps = 3\n",
            "differs",
        ),
        ("[[axes]]\nkey = \"backup_bearings[0].stiffness\"\nfrom = \"1e7 N/m\"\nto = \"1e9 N/m\"\n", "steps"),
        ("[[axes]]\nkey = \"backup_bearings[0].housing.mass\"\nfactors = [2]\n", "not set in the base model"),
        ("[design]\nkind = \"sobol\"\n[[axes]]\nkey = \"event.drop_speed\"\nvalues = [\"1 rpm\"]\n", "design.kind"),
        ("", "at least one [[axes]]"),
        // the axis' column is in one unit: a list in two is refused, not mislabelled
        ("[[axes]]\nkey = \"event.drop_speed\"\nvalues = [\"1000 rpm\", \"50 Hz\"]\n", "value 2 is in `Hz`"),
        // issue 25, part 4: what a sweep would ignore or hide is refused
        ("axes = []\n", "at least one [[axes]]"),
        (
            "[[axes]]\nkey = \"event.drop_speed\"\nvalues = [\"1000 rpm\"]\nfrom = \"1 rpm\"\nto = \"2 rpm\"\nsteps = 2\n",
            "give one of values and from/to/steps, not both",
        ),
        ("[[axes]]\nkey = \"backup_bearings[0].friction\"\nvalues = [0.1]\nfactors = [2]\n", "values and factors"),
        (
            "[[axes]]\nkey = \"event.drop_speed\"\nname = \"speed\"\nvalues = [\"1000 rpm\"]\n\
             [[axes]]\nkey = \"backup_bearings[0].friction\"\nname = \"speed\"\nvalues = [0.1]\n",
            "`speed` is axes[0]'s name too",
        ),
        (
            "[[axes]]\nkey = \"event.drop_speed\"\nname = \"a\"\nvalues = [\"1000 rpm\"]\n\
             [[axes]]\nkeys = [\"backup_bearings[0].friction\", \"event.drop_speed\"]\nname = \"b\"\nvalues = [0.1]\n",
            "`event.drop_speed` is set by axes[0] too",
        ),
        ("[outputs]\ntimeseries = \"yes\"\n[[axes]]\nkey = \"event.drop_speed\"\nvalues = [\"1 rpm\"]\n", "expected true or false"),
        // every count a user can type is bounded before it is laid out (part 2)
        (
            "[[axes]]\nkey = \"event.drop_speed\"\nfrom = \"1 rpm\"\nto = \"2 rpm\"\nsteps = 1000000000\n",
            "expected at most 1000000 steps",
        ),
        (
            "[design]\nkind = \"monte_carlo\"\nsamples = 1000000000000\n[[axes]]\nkey = \"event.drop_speed\"\nfrom = \"1 rpm\"\nto = \"2 rpm\"\n",
            "expected at most 1000000 samples",
        ),
        (
            "[[axes]]\nkey = \"event.drop_speed\"\nfrom = \"1 rpm\"\nto = \"2 rpm\"\nsteps = 1000\n\
             [[axes]]\nkey = \"backup_bearings[0].friction\"\nfrom = 0.1\nto = 0.2\nsteps = 1001\n",
            "a grid of 1.001e6 runs",
        ),
    ];
    for (body, expected) in cases {
        let errs = spec(&format!("{HEAD}{body}")).expect_err(body);
        let all: String = errs.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("\n");
        assert!(all.contains(expected), "{body}: `{expected}` not in {all}");
    }
    assert!(spec("version = 2\nbase = \"thesis_rig\"\n[[axes]]\nkey = \"event.end_time\"\nvalues = [\"2 s\"]\n")
        .unwrap_err()
        .iter()
        .any(|e| e.path == "version"));
    assert!(spec("version = 1\nbase = \"nowhere.toml\"\n").unwrap_err()[0].to_string().contains("nowhere.toml"));
}

/// The example sweeps of examples/sweeps/ (the thesis' studies) parse and check, with the run
/// counts they promise.
#[test]
fn example_sweeps_are_valid() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/sweeps");
    let expected = [
        ("stiffness_damping.toml", 1200),
        ("friction.toml", 8),
        ("race_inertia.toml", 8),
        ("unbalance.toml", 8),
        ("uncertainty.toml", 100),
        ("delevitation_angle.toml", 72),
        ("failure_atlas.toml", 39),
        ("runout.toml", 12),
        ("failure_instant.toml", 24),
    ];
    for (file, runs) in expected {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        let s = spec(&text).unwrap_or_else(|e| panic!("{file}: {e:?}"));
        assert_eq!(expand(&s).len(), runs, "{file}");
    }
}
