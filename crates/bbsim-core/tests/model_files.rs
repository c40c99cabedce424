use bbsim_core::io::parse_model;

fn show(s: &str) {
    match std::panic::catch_unwind(|| parse_model(s, "x")) {
        Ok(Ok(m)) => println!("OK: {} elements, {} stations {:?}", m.rotor.elements.len(), m.stations.len(), m.rotor.elements[0].shear_coefficient),
        Ok(Err(e)) => println!("{e}"),
        Err(_) => println!("PANIC"),
    }
}

#[test]
fn probe() {
    let base = "version = 1\n[[materials]]\nname = \"steel\"\nyoungs_modulus = \"211 GPa\"\ndensity = 7810\npoisson_ratio = 0.3\n[[shaft]]\nlength = \"100 mm\"\nouter_diameter = \"30 mm\"\nelements = 2\n";
    show(&format!("{base}[rotor]\nshear_coefficient = 0.85\n"));
    show(&format!("[rotor]\nshear_coefficient = 0.85\n{base}"));
    show(&format!("{base}[rotor]\nshear_coefficient = \"cowper\"\n"));
    show(&format!("{base}[[stations]]\nname = \"a\"\nnode = 0\n[[stations]]\nname = \"a\"\nnode = 1\n"));
    show(&format!("{base}[[shafts]]\nlength = 1\n"));
    show(&format!("{base}[shaft_dampin]\ntype = \"none\"\n"));
    show(&format!("{base}[[shaft]]\nlength = 1\nouter_diameter = \"3 W^100\"\n"));
    show(&format!("{base}[[shaft]]\nlengthh = 1\nouter_diameter = \"3 mm\"\n"));
    show(&format!("{base}[[materials]]\nname = \"steel\"\nyoungs_modulus = \"211 GPa\"\ndensity = 7810\npoisson_ratio = 0.3\n"));
    show("version = 1\nname = \"é\"\n");
    show("version = 1\né = 1\n");
    show("version = 1\nx = \"é");
    show("[[shaft]]\nlength = 1\n");
    show("version = 2\n");
    show(&format!("{base}[[supports]]\nnode = 0\nkxx = 1e6\n[[supports]]\nnode = 0\nkxx = 1e6\n"));
    show(&format!("{base}[[disks]]\nnode = 1\nmass = 1\n"));
}
