//! The thesis rig levitated throughout, for the unbalance round trips (shared by the core's
//! and the CLI's tests).

/// The thesis rig levitated throughout at `rpm` for `end` s, with linear AMBs (k = 4e5 N/m,
/// c = 300 N·s/m, the rig's PD equivalent) or its controller AMBs.
pub fn rig_text(linear: bool, rpm: f64, end: f64) -> String {
    let mut out = String::new();
    for line in bbsim_core::THESIS_RIG_TOML.lines() {
        let l = line.trim_start();
        if linear && l.starts_with("model = \"controller\"") {
            out += "model = \"linear\"\nstiffness = \"4e5 N/m\"\ndamping = \"300 N*s/m\"\n";
        } else if linear && l.starts_with("coil_resistance") {
        } else if l.starts_with("failure_time") {
            out += "never_fail = true\n";
        } else if l.starts_with("drop_speed") {
            out += &format!("drop_speed = \"{rpm} rpm\"\n");
        } else if l.starts_with("end_time") {
            out += &format!("end_time = \"{end} s\"\n");
        } else {
            out += line;
            out.push('\n');
        }
    }
    out
}
