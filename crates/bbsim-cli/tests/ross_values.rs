//! Every number of a ROSS file made bad, one at a time (issue 25, part 4: "look for the rest of
//! each kind"): `import-ross` either converts it to a model that loads, or refuses it with a
//! message that names where it is (a ROSS element, table or key), never a panic and never "a
//! bbsim bug". The fixtures cover shaft elements, disks, bearings with coefficient tables,
//! seals, couplings, linked supports and point masses.

use std::path::Path;

fn fixture(name: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../bbsim-core/tests/fixtures/ross").join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn every_ross_number_made_bad_is_converted_or_named() {
    let dir = std::env::temp_dir().join(format!("bbsim-ross-values-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (mut cases, mut refused) = (0, 0);
    for name in ["conical.toml", "coupling.toml", "linked_support.toml", "flags.toml", "added_mass.toml"] {
        let text = fixture(name);
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let Some((key, value)) = line.split_once(" = ") else { continue };
            if key.starts_with('#') || key.starts_with('[') || value.trim().parse::<f64>().is_err() {
                continue;
            }
            for bad in ["0.0", "-1.0", "1e300", "nan", "inf"] {
                let mut mutated: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
                mutated[i] = format!("{key} = {bad}");
                let ross = dir.join(format!("{cases}.toml"));
                std::fs::write(&ross, mutated.join("\n")).unwrap();
                let out = dir.join(format!("{cases}_bbsim.toml"));
                let what = format!("{name}:{}: {key} = {bad}", i + 1);
                let result =
                    std::panic::catch_unwind(|| bbsim_output::ross_import::import_ross_file(&ross, &out, true));
                cases += 1;
                match result {
                    Err(_) => panic!("{what}: panicked"),
                    Ok(Ok(_)) => {
                        if std::env::var_os("BBSIM_LIST_ACCEPTED").is_some() {
                            eprintln!("accepted {what}");
                        }
                    }
                    Ok(Err(e)) => {
                        refused += 1;
                        let msg = format!("{e:#}");
                        assert!(!msg.contains("bug"), "{what}: {msg}");
                        // named: the ROSS element (its table) or the key itself
                        let header = lines[..i].iter().rev().find(|l| l.starts_with('[')).copied().unwrap_or("");
                        // ["Class_tag"] or ["Class_tag".material]: the quoted name
                        let table = header.split('"').nth(1).unwrap_or(header.trim_matches(|c| c == '[' || c == ']'));
                        let element = table.split_once('_').map_or(table, |(_, tag)| tag);
                        assert!(
                            msg.contains(element) || msg.contains(&format!("`{key}`")),
                            "{what}: the message names neither {table:?} nor `{key}`: {msg}"
                        );
                    }
                }
            }
        }
    }
    eprintln!("{cases} bad values: {refused} refused by name, the rest converted to a model that loads");
    assert!(cases > 400 && refused > cases / 3, "{cases} cases, {refused} refused");
}
