//! Minimal VTK XML writers: `.vti` image data (fluid fields on the lattice), `.vtp` poly data (body outlines as
//! closed polygons) and a `.pvd` collection indexing them by time.
//!
//! Files are ASCII, `version="1.0"`, `byte_order="LittleEndian"` (VTK File Formats, XML section,
//! <https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html>). Vectors are written with three
//! components (z = 0), as ParaView expects. All files are written atomically
//! ([`super::atomic::write_atomic`]). [`parse_data_array`] reads a named `DataArray` back (used by the tests).

use super::atomic::write_atomic;
use crate::error::CasesError;
use crate::observables::{Pt2, Vec2};
use std::fmt::Write as _;
use std::path::Path;

/// A point-data field on the lattice.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub enum GridField<'a> {
    /// One value per node (flat index `j·nx + i`).
    Scalar(&'a [f64]),
    /// One 2D vector per node.
    Vector(&'a [Vec2]),
}

/// Geometry of the image data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageGeometry {
    /// Nodes along x.
    pub nx: usize,
    /// Nodes along y.
    pub ny: usize,
    /// Node spacing (physical or lattice units, as the caller chooses).
    pub spacing: f64,
    /// Coordinates of node (0, 0).
    pub origin: [f64; 2],
}

fn push_values(s: &mut String, vals: impl Iterator<Item = f64>) {
    for (k, v) in vals.enumerate() {
        if k % 6 == 0 {
            s.push_str("\n          ");
        } else {
            s.push(' ');
        }
        let _ = write!(s, "{v:.9e}");
    }
    s.push('\n');
}

/// Renders a `.vti` file as a string.
///
/// # Errors
/// [`CasesError::Output`] if a field's length differs from `nx·ny`.
pub fn vti_string(
    geom: &ImageGeometry,
    fields: &[(&str, GridField<'_>)],
) -> Result<String, CasesError> {
    let n = geom.nx * geom.ny;
    let (ex, ey) = (geom.nx - 1, geom.ny - 1);
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n");
    s.push_str("<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">\n");
    let _ = writeln!(
        s,
        "  <ImageData WholeExtent=\"0 {ex} 0 {ey} 0 0\" Origin=\"{:e} {:e} 0\" Spacing=\"{:e} {:e} 1\">",
        geom.origin[0], geom.origin[1], geom.spacing, geom.spacing
    );
    let _ = writeln!(s, "    <Piece Extent=\"0 {ex} 0 {ey} 0 0\">");
    s.push_str("      <PointData>\n");
    for (name, f) in fields {
        match f {
            GridField::Scalar(v) => {
                if v.len() != n {
                    return Err(CasesError::Output {
                        what: format!("VTI field {name}"),
                        message: format!("length {} != nx·ny = {n}", v.len()),
                    });
                }
                let _ = write!(
                    s,
                    "        <DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">"
                );
                push_values(&mut s, v.iter().copied());
            }
            GridField::Vector(v) => {
                if v.len() != n {
                    return Err(CasesError::Output {
                        what: format!("VTI field {name}"),
                        message: format!("length {} != nx·ny = {n}", v.len()),
                    });
                }
                let _ = write!(
                    s,
                    "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"3\" format=\"ascii\">"
                );
                push_values(&mut s, v.iter().flat_map(|u| [u.x, u.y, 0.0]));
            }
        }
        s.push_str("        </DataArray>\n");
    }
    s.push_str("      </PointData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n");
    Ok(s)
}

/// Writes a `.vti` file atomically.
///
/// # Errors
/// As [`vti_string`], or [`CasesError::Io`].
pub fn write_vti(
    path: &Path,
    geom: &ImageGeometry,
    fields: &[(&str, GridField<'_>)],
) -> Result<(), CasesError> {
    write_atomic(path, vti_string(geom, fields)?.as_bytes())
}

/// Renders a `.vtp` file with one closed polygon per body and a point field `body` (body index).
pub fn vtp_string(bodies: &[&[Pt2]]) -> String {
    let n_pts: usize = bodies.iter().map(|b| b.len()).sum();
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n");
    s.push_str(
        "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <PolyData>\n",
    );
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{n_pts}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">",
        bodies.len()
    );
    s.push_str(
        "      <PointData>\n        <DataArray type=\"Int32\" Name=\"body\" format=\"ascii\">",
    );
    push_values(
        &mut s,
        bodies
            .iter()
            .enumerate()
            .flat_map(|(k, b)| std::iter::repeat_n(k as f64, b.len())),
    );
    s.push_str("        </DataArray>\n      </PointData>\n");
    s.push_str("      <Points>\n        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">");
    push_values(
        &mut s,
        bodies
            .iter()
            .flat_map(|b| b.iter().flat_map(|p| [p.x, p.y, 0.0])),
    );
    s.push_str("        </DataArray>\n      </Points>\n      <Polys>\n");
    s.push_str("        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">");
    push_values(&mut s, (0..n_pts).map(|k| k as f64));
    s.push_str("        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">");
    let mut acc = 0usize;
    push_values(
        &mut s,
        bodies.iter().map(|b| {
            acc += b.len();
            acc as f64
        }),
    );
    s.push_str("        </DataArray>\n      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    // integer arrays must not carry exponents: rewrite them
    integer_arrays_plain(&s)
}

/// Rewrites the values of `Int32`/`Int64` arrays as plain integers (the writer formats all numbers alike).
fn integer_arrays_plain(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut in_int = false;
    for line in s.lines() {
        let t = line.trim_start();
        if t.starts_with("<DataArray") {
            in_int = t.contains("type=\"Int");
            // values follow on the next lines
            out.push_str(line);
        } else if t.starts_with("</DataArray") {
            in_int = false;
            out.push_str(line);
        } else if in_int && !t.is_empty() {
            let vals: Vec<String> = t
                .split_whitespace()
                .map(|v| format!("{}", v.parse::<f64>().unwrap_or(0.0).round() as i64))
                .collect();
            out.push_str("          ");
            out.push_str(&vals.join(" "));
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// Writes a `.vtp` file atomically.
///
/// # Errors
/// [`CasesError::Io`].
pub fn write_vtp(path: &Path, bodies: &[&[Pt2]]) -> Result<(), CasesError> {
    write_atomic(path, vtp_string(bodies).as_bytes())
}

/// A `.pvd` collection: datasets indexed by time (and a part number per file kind).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PvdCollection {
    /// `(time, part, relative file name)`.
    pub entries: Vec<(f64, u32, String)>,
}

impl PvdCollection {
    /// Adds a dataset.
    pub fn push(&mut self, time: f64, part: u32, file: impl Into<String>) {
        self.entries.push((time, part, file.into()));
    }

    /// Renders the collection.
    pub fn to_xml(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, part, f) in &self.entries {
            let _ = writeln!(
                s,
                "    <DataSet timestep=\"{t:.9e}\" group=\"\" part=\"{part}\" file=\"{f}\"/>"
            );
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }

    /// Writes the collection atomically.
    ///
    /// # Errors
    /// [`CasesError::Io`].
    pub fn write(&self, path: &Path) -> Result<(), CasesError> {
        write_atomic(path, self.to_xml().as_bytes())
    }
}

/// Reads the values of the `DataArray` named `name` from VTK XML text written by this module.
///
/// Returns `None` if the array is absent or a value does not parse.
pub fn parse_data_array(xml: &str, name: &str) -> Option<Vec<f64>> {
    let key = format!("Name=\"{name}\"");
    let start = xml.find(&key)?;
    let body_start = start + xml[start..].find('>')? + 1;
    let body_end = body_start + xml[body_start..].find("</DataArray>")?;
    xml[body_start..body_end]
        .split_whitespace()
        .map(|v| v.parse::<f64>().ok())
        .collect()
}

/// Reads an attribute value (`attr="…"`) of the first element `tag` in VTK XML text.
pub fn parse_attribute(xml: &str, tag: &str, attr: &str) -> Option<String> {
    let start = xml.find(&format!("<{tag}"))?;
    let end = start + xml[start..].find('>')?;
    let el = &xml[start..end];
    let key = format!("{attr}=\"");
    let a = el.find(&key)? + key.len();
    let b = a + el[a..].find('"')?;
    Some(el[a..b].to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vti_round_trips_scalar_and_vector_fields() {
        let (nx, ny) = (5, 3);
        let rho: Vec<f64> = (0..nx * ny).map(|k| 1.0 + 1e-3 * k as f64).collect();
        let u: Vec<Vec2> = (0..nx * ny)
            .map(|k| Vec2::new(k as f64 * 0.1, -(k as f64) / 7.0))
            .collect();
        let geom = ImageGeometry {
            nx,
            ny,
            spacing: 0.25,
            origin: [0.0, 0.0],
        };
        let dir = std::env::temp_dir().join(format!("capillary-vtk-{}", std::process::id()));
        let path = dir.join("f.vti");
        write_vti(
            &path,
            &geom,
            &[
                ("density", GridField::Scalar(&rho)),
                ("velocity", GridField::Vector(&u)),
            ],
        )
        .unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            parse_attribute(&text, "ImageData", "WholeExtent").unwrap(),
            "0 4 0 2 0 0"
        );
        let r = parse_data_array(&text, "density").unwrap();
        assert_eq!(r.len(), nx * ny);
        for (a, b) in r.iter().zip(&rho) {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs(),
                "density read back {a} vs {b}"
            );
        }
        let v = parse_data_array(&text, "velocity").unwrap();
        assert_eq!(v.len(), 3 * nx * ny);
        for (k, w) in u.iter().enumerate() {
            assert!((v[3 * k] - w.x).abs() <= 1e-9 * w.x.abs().max(1e-300));
            assert!((v[3 * k + 1] - w.y).abs() <= 1e-9 * w.y.abs().max(1e-300));
            assert_eq!(v[3 * k + 2], 0.0);
        }
        assert!(write_vti(&path, &geom, &[("bad", GridField::Scalar(&rho[..3]))]).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn vtp_round_trips_polygons_and_pvd_lists_files() {
        let a = [Pt2::new(0.0, 0.0), Pt2::new(1.0, 0.0), Pt2::new(0.0, 1.0)];
        let b = [
            Pt2::new(2.0, 2.0),
            Pt2::new(3.0, 2.0),
            Pt2::new(3.0, 3.0),
            Pt2::new(2.0, 3.0),
        ];
        let s = vtp_string(&[&a, &b]);
        assert_eq!(parse_attribute(&s, "Piece", "NumberOfPoints").unwrap(), "7");
        assert_eq!(parse_attribute(&s, "Piece", "NumberOfPolys").unwrap(), "2");
        let pts = parse_data_array(&s, "Points").unwrap();
        assert_eq!(pts.len(), 21);
        assert_eq!(&pts[9..12], &[2.0, 2.0, 0.0]);
        assert_eq!(parse_data_array(&s, "offsets").unwrap(), vec![3.0, 7.0]);
        assert_eq!(
            parse_data_array(&s, "connectivity").unwrap(),
            (0..7).map(|k| k as f64).collect::<Vec<_>>()
        );
        assert!(
            s.contains("          0 1 2 3 4 5"),
            "integer arrays are plain integers:\n{s}"
        );
        let mut pvd = PvdCollection::default();
        pvd.push(0.0, 0, "fluid_000000.vti");
        pvd.push(0.5, 1, "bodies_000001.vtp");
        let x = pvd.to_xml();
        assert_eq!(x.matches("<DataSet").count(), 2);
        assert!(x.contains("file=\"bodies_000001.vtp\""));
        assert!(x.contains("timestep=\"5.000000000e-1\""));
    }
}
