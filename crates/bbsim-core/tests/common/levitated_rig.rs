//! The thesis rig levitated throughout, for the unbalance round trips (shared by the core's
//! and the CLI's tests).

/// The thesis rig levitated throughout at `rpm` for `end` s, with linear AMBs (k = 4e5 N/m,
/// c = 300 N·s/m, the PD equivalent of the rig's \[assumed\] gains before its calibration) or its
/// controller AMBs.
///
/// The rig is a test bed here, not the subject: the text sets its own AMB gains and unbalance,
/// the values these round trips were written for, whatever the built-in rig holds. Controller
/// gains kp = 6 700 A/m, kd = 4 A·s/m (the built-in rig's calibrated 1.950e4 A/m and
/// 2.552 A·s/m put a resonance near 6 000 r/min, where bearing one's orbit reaches its
/// clearance), and the unbalance 163 g·mm at 0° (amb1) and 128 g·mm at 29.71° (amb2), the
/// `TRUE_ME` of the tests (the built-in rig applies the calibrated 110.1 g·mm at 0° and
/// 79.5 g·mm at −40.9°).
pub fn rig_text(linear: bool, rpm: f64, end: f64) -> String {
    let mut out = String::from(
        "# A test bed of the unbalance round trips (crates/bbsim-core/tests/common/levitated_rig.rs):\n\
         # the thesis rig with its own AMB gains and unbalance, not the built-in rig's calibrated ones:\n\
         # controller kp 6700 A/m, kd 4 A*s/m (or linear AMBs, 4e5 N/m, 300 N*s/m), 163 g*mm at 0 deg\n\
         # and 128 g*mm at 29.71 deg. The comments below are the built-in rig's.\n",
    );
    let mut unbalance = 0;
    for line in bbsim_core::THESIS_RIG_TOML.lines() {
        let l = line.trim_start();
        if l.starts_with("[[unbalance]]") {
            unbalance += 1;
        }
        if linear && l.starts_with("model = \"controller\"") {
            out += "model = \"linear\"\nstiffness = \"4e5 N/m\"\ndamping = \"300 N*s/m\"\n";
        } else if linear && (l.starts_with("coil_resistance") || l.starts_with("kp =") || l.starts_with("kd =")) {
        } else if l.starts_with("kp =") {
            out += "kp = \"6700 A/m\"\n";
        } else if l.starts_with("kd =") {
            out += "kd = \"4 A*s/m\"\n";
        } else if l.starts_with("magnitude =") && unbalance > 0 {
            out += if unbalance == 1 { "magnitude = \"163 g*mm\"\n" } else { "magnitude = \"128 g*mm\"\n" };
        } else if l.starts_with("phase =") && unbalance > 0 {
            out += if unbalance == 1 { "phase = \"0 deg\"\n" } else { "phase = \"29.71 deg\"\n" };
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
    assert_eq!(unbalance, 2, "the rig's two [[unbalance]] tables");
    out
}
