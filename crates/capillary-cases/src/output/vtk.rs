//! VTK XML writers: `.vti` image data (fluid fields on the lattice), `.vtp` poly data (body outlines, ligand
//! sites) and a `.pvd` collection indexing them by time; and a reader for the files this module writes.
//!
//! # Format
//! VTK XML, `version="1.0"`, `byte_order="LittleEndian"`, `header_type="UInt64"` (VTK File Formats, XML section,
//! <https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html>). Every point and cell array is
//! **binary, appended raw**: the XML header declares each `DataArray` with `format="appended"` and an `offset`,
//! and the data follow in one `<AppendedData encoding="raw">` block after a `_` marker, each array as a UInt64
//! byte count followed by its values in little-endian IEEE 754 (Float64) or two's complement (Int32, Int64,
//! UInt8). Raw rather than base64: 8 bytes per Float64 instead of 10.7, no encoding pass, read by VTK ≥ 5 and
//! ParaView. Field data (provenance strings, the time) are small and written inline as ASCII so that they can be
//! read with a text editor; each file also starts with an XML comment naming the code, commit and config hash.
//!
//! Vectors have three components (z = 0) and symmetric 2D tensors nine (a 3×3 matrix, row-major, zero z row and
//! column), as ParaView expects. All files are written atomically ([`super::atomic::write_atomic`]).
//!
//! The writers format only the XML header (a few hundred bytes); the values are copied as bytes into one buffer
//! allocated once at its final size.
//!
//! [`VtkFile::parse`] reads the files back (the crate's tests; any other reader of the format works too).

use super::atomic::write_atomic;
use crate::error::CasesError;
use crate::observables::{Pt2, Vec2};
use std::fmt::Write as _;
use std::path::Path;

/// Values of one data array.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub enum Values<'a> {
    /// One Float64 per tuple.
    Scalar(&'a [f64]),
    /// 2D vectors, written as three Float64 components (z = 0).
    Vector(&'a [Vec2]),
    /// Symmetric 2D tensors `[xx, xy, yy]`, written as nine Float64 components (3×3, z row and column zero).
    SymTensor(&'a [[f64; 3]]),
    /// One Int32 per tuple.
    Int32(&'a [i32]),
    /// One Int64 per tuple.
    Int64(&'a [i64]),
    /// One UInt8 per tuple.
    UInt8(&'a [u8]),
}

impl Values<'_> {
    /// Number of tuples.
    pub fn len(&self) -> usize {
        match self {
            Values::Scalar(v) => v.len(),
            Values::Vector(v) => v.len(),
            Values::SymTensor(v) => v.len(),
            Values::Int32(v) => v.len(),
            Values::Int64(v) => v.len(),
            Values::UInt8(v) => v.len(),
        }
    }
    /// Whether there is no tuple.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    fn components(&self) -> usize {
        match self {
            Values::Vector(_) => 3,
            Values::SymTensor(_) => 9,
            _ => 1,
        }
    }
    fn vtk_type(&self) -> &'static str {
        match self {
            Values::Scalar(_) | Values::Vector(_) | Values::SymTensor(_) => "Float64",
            Values::Int32(_) => "Int32",
            Values::Int64(_) => "Int64",
            Values::UInt8(_) => "UInt8",
        }
    }
    fn bytes(&self) -> usize {
        let width = match self {
            Values::Int32(_) => 4,
            Values::UInt8(_) => 1,
            _ => 8,
        };
        self.len() * self.components() * width
    }
    fn write(&self, out: &mut Vec<u8>) {
        let f = |out: &mut Vec<u8>, x: f64| out.extend_from_slice(&x.to_le_bytes());
        match self {
            Values::Scalar(v) => v.iter().for_each(|x| f(out, *x)),
            Values::Vector(v) => v.iter().for_each(|u| {
                f(out, u.x);
                f(out, u.y);
                f(out, 0.0);
            }),
            Values::SymTensor(v) => v.iter().for_each(|t| {
                for x in [t[0], t[1], 0.0, t[1], t[2], 0.0, 0.0, 0.0, 0.0] {
                    f(out, x);
                }
            }),
            Values::Int32(v) => v
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            Values::Int64(v) => v
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            Values::UInt8(v) => out.extend_from_slice(v),
        }
    }
}

/// A named data array.
#[derive(Debug, Clone, Copy)]
pub struct Array<'a> {
    /// Array name.
    pub name: &'a str,
    /// Its values.
    pub values: Values<'a>,
}

impl<'a> Array<'a> {
    /// A named array.
    pub fn new(name: &'a str, values: Values<'a>) -> Self {
        Self { name, values }
    }
}

/// One field-data entry (dataset-wide: the time, provenance, units).
#[derive(Debug, Clone, PartialEq)]
pub enum FieldValue {
    /// A Float64 (one tuple).
    Number(String, f64),
    /// A string (one tuple of a `String` array).
    Text(String, String),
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

/// XML escaping for attribute values and comments (`&`, `<`, `>`, `"`; `--` cannot occur in a comment).
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace("--", "- -")
}

/// Header text and appended binary block of one file.
struct Appended {
    xml: String,
    data: Vec<u8>,
}

impl Appended {
    fn new(kind: &str, comment: Option<&str>, data_bytes: usize) -> Self {
        let mut xml = String::with_capacity(4096);
        xml.push_str("<?xml version=\"1.0\"?>\n");
        if let Some(c) = comment {
            let _ = writeln!(xml, "<!-- {} -->", escape(c));
        }
        let _ = writeln!(
            xml,
            "<VTKFile type=\"{kind}\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
        );
        Self {
            xml,
            data: Vec::with_capacity(data_bytes),
        }
    }

    /// Declares an appended array and copies its values.
    fn array(&mut self, indent: &str, a: &Array<'_>) {
        let nc = a.values.components();
        let _ = write!(
            self.xml,
            "{indent}<DataArray type=\"{}\" Name=\"{}\"",
            a.values.vtk_type(),
            escape(a.name)
        );
        if nc > 1 {
            let _ = write!(self.xml, " NumberOfComponents=\"{nc}\"");
        }
        let _ = writeln!(
            self.xml,
            " format=\"appended\" offset=\"{}\"/>",
            self.data.len()
        );
        self.data
            .extend_from_slice(&(a.values.bytes() as u64).to_le_bytes());
        a.values.write(&mut self.data);
    }

    fn field_data(&mut self, indent: &str, fields: &[FieldValue]) {
        if fields.is_empty() {
            return;
        }
        let _ = writeln!(self.xml, "{indent}<FieldData>");
        for f in fields {
            match f {
                FieldValue::Number(name, v) => {
                    let _ = writeln!(
                        self.xml,
                        "{indent}  <DataArray type=\"Float64\" Name=\"{}\" NumberOfTuples=\"1\" format=\"ascii\">{v:e}</DataArray>",
                        escape(name)
                    );
                }
                FieldValue::Text(name, s) => {
                    // ASCII string arrays: the byte values of each string, each string ended by a 0
                    let _ = write!(
                        self.xml,
                        "{indent}  <DataArray type=\"String\" Name=\"{}\" NumberOfTuples=\"1\" format=\"ascii\">",
                        escape(name)
                    );
                    for b in s.bytes().filter(|b| *b != 0) {
                        let _ = write!(self.xml, "{b} ");
                    }
                    self.xml.push_str("0</DataArray>\n");
                }
            }
        }
        let _ = writeln!(self.xml, "{indent}</FieldData>");
    }

    fn finish(self) -> Vec<u8> {
        let tail = "\n  </AppendedData>\n</VTKFile>\n";
        let head = "  <AppendedData encoding=\"raw\">\n   _";
        let mut out =
            Vec::with_capacity(self.xml.len() + head.len() + self.data.len() + tail.len());
        out.extend_from_slice(self.xml.as_bytes());
        out.extend_from_slice(head.as_bytes());
        out.extend_from_slice(&self.data);
        out.extend_from_slice(tail.as_bytes());
        out
    }
}

fn data_bytes(arrays: &[Array<'_>]) -> usize {
    arrays.iter().map(|a| 8 + a.values.bytes()).sum()
}

fn length_error(what: &str, name: &str, got: usize, want: usize) -> CasesError {
    CasesError::Output {
        what: format!("{what} field {name}"),
        message: format!("length {got} != {want}"),
    }
}

/// Renders a `.vti` file: the point arrays `fields` on the `nx × ny` image, field data `field_data`, and the
/// comment line `comment` at the top.
///
/// # Errors
/// [`CasesError::Output`] if an array's length differs from `nx·ny`.
pub fn vti_bytes(
    geom: &ImageGeometry,
    fields: &[Array<'_>],
    field_data: &[FieldValue],
    comment: Option<&str>,
) -> Result<Vec<u8>, CasesError> {
    let n = geom.nx * geom.ny;
    if let Some(a) = fields.iter().find(|a| a.values.len() != n) {
        return Err(length_error("VTI", a.name, a.values.len(), n));
    }
    let (ex, ey) = (geom.nx.saturating_sub(1), geom.ny.saturating_sub(1));
    let mut w = Appended::new("ImageData", comment, data_bytes(fields));
    let _ = writeln!(
        w.xml,
        "  <ImageData WholeExtent=\"0 {ex} 0 {ey} 0 0\" Origin=\"{:e} {:e} 0\" Spacing=\"{:e} {:e} 1\">",
        geom.origin[0], geom.origin[1], geom.spacing, geom.spacing
    );
    w.field_data("    ", field_data);
    let _ = writeln!(w.xml, "    <Piece Extent=\"0 {ex} 0 {ey} 0 0\">");
    w.xml.push_str("      <PointData>\n");
    for a in fields {
        w.array("        ", a);
    }
    w.xml.push_str(
        "      </PointData>\n      <CellData>\n      </CellData>\n    </Piece>\n  </ImageData>\n",
    );
    Ok(w.finish())
}

/// Writes a `.vti` file atomically ([`vti_bytes`]).
///
/// # Errors
/// As [`vti_bytes`], or [`CasesError::Io`].
pub fn write_vti(
    path: &Path,
    geom: &ImageGeometry,
    fields: &[Array<'_>],
    field_data: &[FieldValue],
    comment: Option<&str>,
) -> Result<(), CasesError> {
    write_atomic(path, &vti_bytes(geom, fields, field_data, comment)?)
}

/// Cells of a poly-data piece: VTK `connectivity` (point indices) and `offsets` (end of each cell in it).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Cells {
    /// Point indices of the cells, one after the other.
    pub connectivity: Vec<i64>,
    /// End (exclusive) of each cell in `connectivity`.
    pub offsets: Vec<i64>,
}

impl Cells {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.offsets.len()
    }
    /// Whether there is no cell.
    pub fn is_empty(&self) -> bool {
        self.offsets.is_empty()
    }
    /// One vertex cell per point `first..first + n`.
    pub fn verts(first: usize, n: usize) -> Self {
        Self {
            connectivity: (first..first + n).map(|k| k as i64).collect(),
            offsets: (1..=n).map(|k| k as i64).collect(),
        }
    }
    /// Appends the edges of a closed chain of `n` points starting at point `first`, as 2-point line cells:
    /// edge e joins points `first + e` and `first + (e + 1) mod n`.
    pub fn push_closed_chain(&mut self, first: usize, n: usize) {
        for e in 0..n {
            self.connectivity.push((first + e) as i64);
            self.connectivity.push((first + (e + 1) % n) as i64);
            self.offsets.push(self.connectivity.len() as i64);
        }
    }
}

/// A poly-data piece: points (z = 0), vertex cells or line cells, point and cell arrays.
#[derive(Debug, Clone, Copy)]
pub struct PolyPiece<'a> {
    /// Point coordinates.
    pub points: &'a [Pt2],
    /// Vertex cells (`Verts`).
    pub verts: Option<&'a Cells>,
    /// Line cells (`Lines`).
    pub lines: Option<&'a Cells>,
    /// Point arrays, one tuple per point.
    pub point_data: &'a [Array<'a>],
    /// Cell arrays, one tuple per cell (vertex cells first, then lines, VTK's order).
    pub cell_data: &'a [Array<'a>],
}

/// Renders a `.vtp` file of one piece.
///
/// # Errors
/// [`CasesError::Output`] if an array's length differs from the number of points or cells.
pub fn vtp_bytes(
    piece: &PolyPiece<'_>,
    field_data: &[FieldValue],
    comment: Option<&str>,
) -> Result<Vec<u8>, CasesError> {
    let np = piece.points.len();
    let nv = piece.verts.map_or(0, Cells::len);
    let nl = piece.lines.map_or(0, Cells::len);
    if let Some(a) = piece.point_data.iter().find(|a| a.values.len() != np) {
        return Err(length_error("VTP point", a.name, a.values.len(), np));
    }
    if let Some(a) = piece.cell_data.iter().find(|a| a.values.len() != nv + nl) {
        return Err(length_error("VTP cell", a.name, a.values.len(), nv + nl));
    }
    let cell_bytes =
        |c: Option<&Cells>| c.map_or(0, |c| 16 + 8 * (c.connectivity.len() + c.offsets.len()));
    let bytes = data_bytes(piece.point_data)
        + data_bytes(piece.cell_data)
        + 8
        + 24 * np
        + cell_bytes(piece.verts)
        + cell_bytes(piece.lines);
    let mut w = Appended::new("PolyData", comment, bytes);
    w.xml.push_str("  <PolyData>\n");
    w.field_data("    ", field_data);
    let _ = writeln!(
        w.xml,
        "    <Piece NumberOfPoints=\"{np}\" NumberOfVerts=\"{nv}\" NumberOfLines=\"{nl}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    w.xml.push_str("      <PointData>\n");
    for a in piece.point_data {
        w.array("        ", a);
    }
    w.xml.push_str("      </PointData>\n      <CellData>\n");
    for a in piece.cell_data {
        w.array("        ", a);
    }
    w.xml.push_str("      </CellData>\n      <Points>\n");
    let pts: Vec<Vec2> = piece.points.iter().map(|p| p.coords).collect();
    w.array("        ", &Array::new("Points", Values::Vector(&pts)));
    w.xml.push_str("      </Points>\n");
    for (tag, cells) in [("Verts", piece.verts), ("Lines", piece.lines)] {
        if let Some(c) = cells {
            let _ = writeln!(w.xml, "      <{tag}>");
            w.array(
                "        ",
                &Array::new("connectivity", Values::Int64(&c.connectivity)),
            );
            w.array(
                "        ",
                &Array::new("offsets", Values::Int64(&c.offsets)),
            );
            let _ = writeln!(w.xml, "      </{tag}>");
        }
    }
    w.xml.push_str("    </Piece>\n  </PolyData>\n");
    Ok(w.finish())
}

/// Writes a `.vtp` file atomically ([`vtp_bytes`]).
///
/// # Errors
/// As [`vtp_bytes`], or [`CasesError::Io`].
pub fn write_vtp(
    path: &Path,
    piece: &PolyPiece<'_>,
    field_data: &[FieldValue],
    comment: Option<&str>,
) -> Result<(), CasesError> {
    write_atomic(path, &vtp_bytes(piece, field_data, comment)?)
}

/// A `.pvd` collection: datasets indexed by time (and a part number per file kind).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PvdCollection {
    /// `(time, part, relative file name)`; the run writes the time in seconds.
    pub entries: Vec<(f64, u32, String)>,
    /// Comment line written at the top (provenance), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub comment: Option<String>,
}

impl PvdCollection {
    /// Adds a dataset.
    pub fn push(&mut self, time: f64, part: u32, file: impl Into<String>) {
        self.entries.push((time, part, file.into()));
    }

    /// Renders the collection.
    pub fn to_xml(&self) -> String {
        let mut s = String::from("<?xml version=\"1.0\"?>\n");
        if let Some(c) = &self.comment {
            let _ = writeln!(s, "<!-- {} -->", escape(c));
        }
        s.push_str(
            "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, part, f) in &self.entries {
            let _ = writeln!(
                s,
                "    <DataSet timestep=\"{t:.9e}\" group=\"\" part=\"{part}\" file=\"{}\"/>",
                escape(f)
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

/// One data array read back by [`VtkFile::parse`].
#[derive(Debug, Clone, PartialEq)]
pub struct ReadArray {
    /// Section: `PointData`, `CellData`, `FieldData`, `Points`, `Verts` or `Lines`.
    pub section: String,
    /// Array name.
    pub name: String,
    /// Components per tuple.
    pub components: usize,
    /// Values (integers converted exactly; strings: their bytes).
    pub values: Vec<f64>,
}

/// A VTK XML file as written by this module, read back: the XML header and every array.
#[derive(Debug, Clone, PartialEq)]
pub struct VtkFile {
    /// The XML text before the appended data.
    pub header: String,
    /// Every `DataArray`, in file order.
    pub arrays: Vec<ReadArray>,
}

fn attr<'a>(el: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let a = el.find(&key)? + key.len();
    let b = a + el[a..].find('"')?;
    Some(&el[a..b])
}

impl VtkFile {
    /// Parses VTK XML bytes with ASCII or appended-raw arrays (UInt64 headers, little endian).
    ///
    /// # Errors
    /// A message naming what is malformed.
    pub fn parse(bytes: &[u8]) -> Result<Self, String> {
        const MARK: &[u8] = b"<AppendedData encoding=\"raw\">";
        let (head_end, data) = match bytes.windows(MARK.len()).position(|w| w == MARK) {
            Some(p) => {
                let us = p + bytes[p..]
                    .iter()
                    .position(|b| *b == b'_')
                    .ok_or("no `_` after <AppendedData>")?;
                (p, Some(&bytes[us + 1..]))
            }
            None => (bytes.len(), None),
        };
        let header = std::str::from_utf8(&bytes[..head_end])
            .map_err(|e| format!("header is not UTF-8: {e}"))?
            .to_string();
        if data.is_some() && !header.contains("header_type=\"UInt64\"") {
            return Err("appended data without header_type=\"UInt64\"".into());
        }
        let mut arrays = Vec::new();
        let mut section = String::new();
        let mut rest = header.as_str();
        while let Some(lt) = rest.find('<') {
            rest = &rest[lt..];
            let gt = rest.find('>').ok_or("unterminated tag")?;
            let el = &rest[..=gt];
            let tag: String = el[1..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '/')
                .collect();
            if matches!(
                tag.as_str(),
                "PointData" | "CellData" | "FieldData" | "Points" | "Verts" | "Lines"
            ) {
                section = tag.clone();
            }
            if tag == "DataArray" {
                let name = attr(el, "Name")
                    .ok_or("DataArray without Name")?
                    .to_string();
                let ty = attr(el, "type").ok_or("DataArray without type")?;
                let nc: usize = attr(el, "NumberOfComponents")
                    .map_or(Ok(1), str::parse)
                    .map_err(|e| format!("{name}: {e}"))?;
                let format = attr(el, "format").unwrap_or("ascii");
                let values = if format == "appended" {
                    let data =
                        data.ok_or_else(|| format!("{name}: appended without AppendedData"))?;
                    let off: usize = attr(el, "offset")
                        .ok_or_else(|| format!("{name}: no offset"))?
                        .parse()
                        .map_err(|e| format!("{name}: offset {e}"))?;
                    let n = data
                        .get(off..off + 8)
                        .map(|b| u64::from_le_bytes(b.try_into().unwrap_or_default()) as usize)
                        .ok_or_else(|| format!("{name}: offset {off} beyond the data"))?;
                    let raw = data
                        .get(off + 8..off + 8 + n)
                        .ok_or_else(|| format!("{name}: {n} bytes beyond the data"))?;
                    decode(ty, raw).ok_or_else(|| format!("{name}: type {ty} or length {n}"))?
                } else {
                    let body_end = rest.find("</DataArray>").ok_or("unterminated DataArray")?;
                    rest[gt + 1..body_end]
                        .split_whitespace()
                        .map(|v| v.parse::<f64>())
                        .collect::<Result<Vec<_>, _>>()
                        .map_err(|e| format!("{name}: {e}"))?
                };
                arrays.push(ReadArray {
                    section: section.clone(),
                    name,
                    components: nc,
                    values,
                });
            }
            rest = &rest[gt + 1..];
        }
        Ok(Self { header, arrays })
    }

    /// The values of the first array named `name` in `section` (any section if empty).
    pub fn array(&self, section: &str, name: &str) -> Option<&[f64]> {
        self.arrays
            .iter()
            .find(|a| a.name == name && (section.is_empty() || a.section == section))
            .map(|a| a.values.as_slice())
    }

    /// A string field-data entry (its bytes up to the terminating 0).
    pub fn text(&self, name: &str) -> Option<String> {
        let v = self.array("FieldData", name)?;
        let bytes: Vec<u8> = v
            .iter()
            .take_while(|b| **b != 0.0)
            .map(|b| *b as u8)
            .collect();
        String::from_utf8(bytes).ok()
    }

    /// An attribute of the first element `tag` of the header.
    pub fn attribute(&self, tag: &str, name: &str) -> Option<String> {
        let start = self.header.find(&format!("<{tag} "))?;
        let end = start + self.header[start..].find('>')?;
        attr(&self.header[start..end], name).map(str::to_string)
    }
}

fn decode(ty: &str, raw: &[u8]) -> Option<Vec<f64>> {
    let width = match ty {
        "Float64" | "Int64" => 8,
        "Int32" => 4,
        "UInt8" => 1,
        _ => return None,
    };
    if !raw.len().is_multiple_of(width) {
        return None;
    }
    Some(
        raw.chunks_exact(width)
            .map(|c| match ty {
                "Float64" => f64::from_le_bytes(c.try_into().unwrap_or_default()),
                "Int64" => i64::from_le_bytes(c.try_into().unwrap_or_default()) as f64,
                "Int32" => i32::from_le_bytes(c.try_into().unwrap_or_default()) as f64,
                _ => c[0] as f64,
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vti_round_trips_scalar_vector_tensor_and_field_data() {
        let (nx, ny) = (5, 3);
        let rho: Vec<f64> = (0..nx * ny).map(|k| 1.0 + 1e-3 * k as f64).collect();
        let u: Vec<Vec2> = (0..nx * ny)
            .map(|k| Vec2::new(k as f64 * 0.1, -(k as f64) / 7.0))
            .collect();
        let s: Vec<[f64; 3]> = (0..nx * ny).map(|k| [k as f64, -1.5, 1e-300]).collect();
        let geom = ImageGeometry {
            nx,
            ny,
            spacing: 0.25,
            origin: [0.0, 0.0],
        };
        let dir = std::env::temp_dir().join(format!("capillary-vtk-{}", std::process::id()));
        let path = dir.join("f.vti");
        let fd = [
            FieldValue::Number("TimeValue".into(), 1.25e-3),
            FieldValue::Text("Software".into(), "capillary-cases 0.1.0 <&>".into()),
        ];
        write_vti(
            &path,
            &geom,
            &[
                Array::new("density", Values::Scalar(&rho)),
                Array::new("velocity", Values::Vector(&u)),
                Array::new("stress", Values::SymTensor(&s)),
            ],
            &fd,
            Some("made by a test -- with a double dash"),
        )
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(
            bytes.len(),
            VtkFile::parse(&bytes).unwrap().header.len()
                + "<AppendedData encoding=\"raw\">\n   _".len()
                + 3 * 8
                + 8 * nx * ny * (1 + 3 + 9)
                + "\n  </AppendedData>\n</VTKFile>\n".len(),
            "8 bytes per value plus a UInt64 count per array"
        );
        let f = VtkFile::parse(&bytes).unwrap();
        assert_eq!(
            f.attribute("ImageData", "WholeExtent").unwrap(),
            "0 4 0 2 0 0"
        );
        assert_eq!(
            f.array("PointData", "density").unwrap(),
            &rho[..],
            "Float64 bitwise"
        );
        let v = f.array("PointData", "velocity").unwrap();
        assert_eq!(v.len(), 3 * nx * ny);
        for (k, w) in u.iter().enumerate() {
            assert_eq!(&v[3 * k..3 * k + 3], &[w.x, w.y, 0.0]);
        }
        let t = f.array("PointData", "stress").unwrap();
        assert_eq!(
            &t[9..18],
            &[1.0, -1.5, 0.0, -1.5, 1e-300, 0.0, 0.0, 0.0, 0.0]
        );
        assert_eq!(f.array("FieldData", "TimeValue").unwrap(), &[1.25e-3]);
        assert_eq!(f.text("Software").unwrap(), "capillary-cases 0.1.0 <&>");
        assert!(!f.header.contains("-- with"), "no `--` inside the comment");
        assert!(
            write_vti(
                &path,
                &geom,
                &[Array::new("bad", Values::Scalar(&rho[..3]))],
                &[],
                None
            )
            .is_err()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn vtp_round_trips_lines_verts_and_cell_data_and_pvd_lists_files() {
        let pts = [
            Pt2::new(0.0, 0.0),
            Pt2::new(1.0, 0.0),
            Pt2::new(0.0, 1.0),
            Pt2::new(5.0, 5.0),
        ];
        let mut lines = Cells::default();
        lines.push_closed_chain(0, 3);
        let verts = Cells::verts(3, 1);
        let body = [0i32, 0, 0, 1];
        let tension = [0.0, 0.5, 1.0, 1.5];
        let flag = [1u8, 0, 1, 0];
        let piece = PolyPiece {
            points: &pts,
            verts: Some(&verts),
            lines: Some(&lines),
            point_data: &[
                Array::new("body", Values::Int32(&body)),
                Array::new("bonded", Values::UInt8(&flag)),
            ],
            cell_data: &[Array::new("tension", Values::Scalar(&tension))],
        };
        let b = vtp_bytes(&piece, &[], None).unwrap();
        let f = VtkFile::parse(&b).unwrap();
        assert_eq!(f.attribute("Piece", "NumberOfPoints").unwrap(), "4");
        assert_eq!(f.attribute("Piece", "NumberOfLines").unwrap(), "3");
        assert_eq!(f.attribute("Piece", "NumberOfVerts").unwrap(), "1");
        assert_eq!(
            &f.array("Points", "Points").unwrap()[9..12],
            &[5.0, 5.0, 0.0]
        );
        assert_eq!(
            f.array("Lines", "connectivity").unwrap(),
            &[0.0, 1.0, 1.0, 2.0, 2.0, 0.0]
        );
        assert_eq!(f.array("Lines", "offsets").unwrap(), &[2.0, 4.0, 6.0]);
        assert_eq!(f.array("Verts", "connectivity").unwrap(), &[3.0]);
        assert_eq!(f.array("PointData", "body").unwrap(), &[0.0, 0.0, 0.0, 1.0]);
        assert_eq!(
            f.array("PointData", "bonded").unwrap(),
            &[1.0, 0.0, 1.0, 0.0]
        );
        assert_eq!(f.array("CellData", "tension").unwrap(), &tension);
        let short = PolyPiece {
            cell_data: &[Array::new("tension", Values::Scalar(&tension[..3]))],
            ..piece
        };
        assert!(vtp_bytes(&short, &[], None).is_err(), "4 cells, 3 values");

        let mut pvd = PvdCollection {
            comment: Some("provenance".into()),
            ..PvdCollection::default()
        };
        pvd.push(0.0, 0, "fluid_000000.vti");
        pvd.push(0.5, 1, "bodies_000001.vtp");
        let x = pvd.to_xml();
        assert_eq!(x.matches("<DataSet").count(), 2);
        assert!(x.contains("file=\"bodies_000001.vtp\""));
        assert!(x.contains("timestep=\"5.000000000e-1\""));
        assert!(x.contains("<!-- provenance -->"));
    }
}
