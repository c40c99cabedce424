//! A run-out table as a CSV file: a header naming two columns with their units (body angle,
//! then radius offset: `angle_deg,offset_um` or `angle [rad],offset [mm]`), one row per point,
//! `#` comments allowed.

use std::path::Path;

use crate::units::{column_unit_factor, Dim};

/// The (angle rad, offset m) columns of the file, or a message naming the file, the column
/// and the line.
pub fn read_runout_csv(path: &Path) -> Result<(Vec<f64>, Vec<f64>), String> {
    let file = path.display();
    let mut rd = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_path(path)
        .map_err(|e| format!("cannot read the run-out table {file}: {e}"))?;
    let names: Vec<String> = rd
        .headers()
        .map_err(|e| format!("{file}: cannot read the header line: {e}"))?
        .iter()
        .map(str::to_string)
        .collect();
    if names.len() != 2 {
        return Err(format!(
            "{file}: the header has {} column(s), {:?}; expected two, the body angle and the radius offset with their units, e.g. `angle_deg,offset_um`",
            names.len(),
            names
        ));
    }
    let unit = |i: usize, dim: Dim, example: &str| {
        column_unit_factor(&names[i], dim).ok_or_else(|| {
            format!(
                "{file}: column `{}` names no unit for {}; name it like `{example}` or `{} [{}]`",
                names[i],
                dim.describe(),
                names[i].split(['_', ' ', '[', '(']).next().unwrap_or(&names[i]),
                example.rsplit('_').next().unwrap_or("")
            )
        })
    };
    let fa = unit(0, Dim::ANGLE, "angle_deg")?;
    let fr = unit(1, Dim::LENGTH, "offset_um")?;
    let (mut angles, mut offsets) = (Vec::new(), Vec::new());
    for (r, rec) in rd.records().enumerate() {
        let line = rec.as_ref().ok().and_then(|x| x.position()).map_or(r + 2, |p| p.line() as usize);
        let rec = rec.map_err(|e| format!("{file}: line {line}: {e}"))?;
        for (j, (factor, out)) in [(fa, &mut angles), (fr, &mut offsets)].into_iter().enumerate() {
            let field = rec.get(j).unwrap_or("");
            let v: f64 = field.parse().ok().filter(|v: &f64| v.is_finite()).ok_or_else(|| {
                format!("{file}: line {line}, column `{}`: `{field}` is not a finite number", names[j])
            })?;
            out.push(v * factor);
        }
    }
    if angles.is_empty() {
        return Err(format!("{file}: the table has a header but no rows"));
    }
    Ok((angles, offsets))
}
