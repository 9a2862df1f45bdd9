//! The DOF map of `mvms export-plant` (README, "Exporting a plant"): which rows of a user's
//! stiffness and mass matrices are the actuators' coils and bodies, the feet, the top-plate
//! centre, the VIBISIO centre, the seismometers and the interferometers, and which are modal.
//! A TOML file; rows are 1-based, as in the matrices' own numbering.
//!
//! One reader ([`DofMap::parse`], [`DofMap::read`]) and one writer ([`DofMap::to_toml`]), so
//! that what `mvms reference` and `mvms reference-plants --matrices` write is what
//! `export-plant` reads: the writer gives every number with the digits that read back to the
//! same bits.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{DMatrix, DVector, Vector3};
use serde::Deserialize;

use crate::structure::plant_data::{GroundGroup, Port};
use crate::structure::ports::{
    ACTUATOR_LABELS, INTERFEROMETER_PORTS, SEISMOMETER_PORTS, TOP_PLATE_PORTS, VIBISIO_PORTS,
};

/// The largest DOF map [`DofMap::read`] opens: a map of a 100,000-DoF model with every
/// reading recovered from a few hundred rows is a few MB.
pub const MAX_DOF_MAP_BYTES: u64 = 64 << 20;

/// One end of an actuator or of an interferometer's beam: a single row along the axis, or the
/// x, y, z rows of its node (then the entry gives the axis).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Point {
    Row(usize),
    Node([usize; 3]),
}

impl Point {
    /// The rows it names.
    pub fn rows(&self) -> Vec<usize> {
        match *self {
            Point::Row(r) => vec![r],
            Point::Node(rows) => rows.to_vec(),
        }
    }
}

/// One actuator: its coil and body ends, and its axis when the ends are nodes.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Actuator {
    pub label: String,
    pub coil: Point,
    pub body: Point,
    #[serde(default)]
    pub axis: Option<[f64; 3]>,
}

/// An interferometer: [head, mirror] rows along the beam, or the head's and mirror's nodes with
/// the beam's axis.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Beam {
    Rows([usize; 2]),
    Nodes { head: [usize; 3], mirror: [usize; 3], axis: [f64; 3] },
}

impl Beam {
    /// Head, mirror and the axis the entry gives.
    pub fn ends(&self) -> (Point, Point, Option<[f64; 3]>) {
        match *self {
            Beam::Rows([head, mirror]) => (Point::Row(head), Point::Row(mirror), None),
            Beam::Nodes { head, mirror, axis } => (Point::Node(head), Point::Node(mirror), Some(axis)),
        }
    }
}

/// What a sensor reads along one axis: a row, or a weighted sum of rows. The sum is for a
/// point the matrices do not hold as a DoF of its own, read from those they do, as a
/// Craig-Bampton reduction recovers an interior node from the interface DoFs and the modal
/// coordinates (or a Nastran output transformation matrix does).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Reading {
    Row(usize),
    Recovered(Recovery),
}

/// The rows and weights of a recovered reading.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recovery {
    pub rows: Vec<usize>,
    pub weights: Vec<f64>,
}

impl Reading {
    /// The rows it names, each with its weight.
    pub fn terms(&self) -> Vec<(usize, f64)> {
        match self {
            Reading::Row(r) => vec![(*r, 1.0)],
            Reading::Recovered(Recovery { rows, weights }) => {
                rows.iter().copied().zip(weights.iter().copied()).collect()
            }
        }
    }

    /// The reading of a port vector (0-based entries): its row where it is one row at +1, else
    /// the weighted sum of its non-zero entries.
    pub fn of_vector(vector: &[f64]) -> Reading {
        let terms: Vec<(usize, f64)> =
            vector.iter().enumerate().filter(|(_, &x)| x != 0.0).map(|(r, &x)| (r + 1, x)).collect();
        match terms.as_slice() {
            [(row, w)] if *w == 1.0 => Reading::Row(*row),
            _ => Reading::Recovered(Recovery {
                rows: terms.iter().map(|(r, _)| *r).collect(),
                weights: terms.iter().map(|(_, w)| *w).collect(),
            }),
        }
    }

    fn check(&self, what: &str) -> Result<(), DofMapProblem> {
        let Reading::Recovered(Recovery { rows, weights }) = self else { return Ok(()) };
        if rows.is_empty() || rows.len() != weights.len() {
            return Err(DofMapProblem::Weights { what: what.into(), rows: rows.len(), weights: weights.len() });
        }
        if let Some(&weight) = weights.iter().find(|w| !w.is_finite()) {
            return Err(DofMapProblem::NotANumber { what: what.into(), weight });
        }
        Ok(())
    }
}

/// A DOF map.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DofMap {
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub actuator: Vec<Actuator>,
    /// Each foot's x, y, z rows.
    pub feet: Vec<[usize; 3]>,
    /// x, y, z, rx, ry, rz of the top-plate centre.
    pub top_plate: [usize; 6],
    #[serde(default)]
    pub vibisio: Option<[Reading; 6]>,
    /// x, y, z of each seismometer (at most four).
    #[serde(default)]
    pub seismometer: Vec<[Reading; 3]>,
    /// Each interferometer (at most six).
    #[serde(default)]
    pub interferometer: Vec<Beam>,
    /// Inclusive ranges [first, last] of modal rows.
    #[serde(default)]
    pub modal: Vec<[usize; 2]>,
    /// The rigid-body mass matrices of the VIBISIO and of the MPLAT with its specimen, for
    /// motions of the top-plate centre: the geometry file carries them for the six-DoF
    /// controllers (the MPLAT's is what the IUT estimator needs).
    #[serde(default)]
    pub vibisio_mass: Option<[[f64; 6]; 6]>,
    #[serde(default)]
    pub mplat_mass: Option<[[f64; 6]; 6]>,
}

/// What is wrong with a DOF map.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DofMapProblem {
    #[error("{0}")]
    Unreadable(String),
    #[error("actuator label \"{label}\" is not one of the MVMS actuators ({known})")]
    UnknownActuator { label: String, known: String },
    #[error("a plant needs at least one foot, at most 4 seismometers and 6 interferometers")]
    Counts,
    #[error("{what} names row {row}, but the matrices have rows 1 to {size}")]
    OutOfRange { what: String, row: usize, size: usize },
    #[error("actuator {label}: coil and body are both row {row}; an actuator pushes between two points")]
    SameRow { label: String, row: usize },
    #[error("{what}: an axis is given, but its ends are single rows (already along the axis); give each end's x, y, z rows, or no axis")]
    AxisOnRows { what: String },
    #[error("{what}: axis {axis:?} has no direction")]
    NoDirection { what: String, axis: [f64; 3] },
    #[error("{what}: its ends are x, y, z rows, so it needs an axis = [x, y, z]")]
    NeedsAxis { what: String },
    #[error("{what}: one end is a single row and the other x, y, z rows; give both the same way")]
    MixedEnds { what: String },
    #[error(
        "{what}: a recovered reading needs as many weights as rows, and at least one ({rows} rows, {weights} weights)"
    )]
    Weights { what: String, rows: usize, weights: usize },
    #[error("{what}: weight {weight} is not a number")]
    NotANumber { what: String, weight: f64 },
    #[error("modal range [{first}, {last}] runs backwards: give [first, last]")]
    Backwards { first: usize, last: usize },
    #[error("row {row} is foot {foot} (tied to the ground) and also {what}")]
    FootTwice { row: usize, foot: usize, what: String },
    #[error("row {row} is {what} and also in the modal range [{first}, {last}]")]
    ModalTwice { row: usize, what: String, first: usize, last: usize },
}

/// A refused DOF map: the file and the problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{origin}: {problem}")]
pub struct DofMapError {
    pub origin: String,
    pub problem: DofMapProblem,
}

/// How [`DofMap::rows`] marks the rows of a recovered reading.
const RECOVERED: &str = "recovered reading of ";

/// The unit axis of an entry whose ends are nodes (`None` for single rows, which lie along the
/// axis already), or why the entry is inconsistent.
///
/// # Errors
/// An axis given for single rows, an axis of no direction, nodes without an axis, or one end
/// of each kind.
pub fn entry_axis(what: &str, ends: [Point; 2], axis: Option<[f64; 3]>) -> Result<Option<Vector3<f64>>, DofMapProblem> {
    match (ends, axis) {
        ([Point::Row(_), Point::Row(_)], None) => Ok(None),
        ([Point::Row(_), Point::Row(_)], Some(_)) => Err(DofMapProblem::AxisOnRows { what: what.into() }),
        ([Point::Node(_), Point::Node(_)], Some(axis)) => {
            let v = Vector3::from(axis);
            let norm = v.norm();
            if !(norm.is_finite() && norm > 0.0) {
                return Err(DofMapProblem::NoDirection { what: what.into(), axis });
            }
            Ok(Some(v / norm))
        }
        ([Point::Node(_), Point::Node(_)], None) => Err(DofMapProblem::NeedsAxis { what: what.into() }),
        _ => Err(DofMapProblem::MixedEnds { what: what.into() }),
    }
}

impl DofMap {
    /// Reads a DOF map from its text; `origin` names it in the messages.
    ///
    /// # Errors
    /// [`DofMapError`] for text that is not a DOF map (its TOML error, with the line), an
    /// actuator label that is not the MVMS's, or no foot, more than 4 seismometers or more
    /// than 6 interferometers. The roles of the rows are checked by [`DofMap::check`].
    ///
    /// ```
    /// use mvms::io::dof_map::DofMap;
    /// let map = DofMap::parse("feet = [[1, 2, 3]]\ntop_plate = [4, 5, 6, 7, 8, 9]\n", "map.toml").unwrap();
    /// assert_eq!(DofMap::parse(&map.to_toml("a map"), "again").unwrap(), map);
    /// assert!(DofMap::parse("feet = []\ntop_plate = [4, 5, 6, 7, 8, 9]\n", "map.toml").is_err());
    /// ```
    pub fn parse(text: &str, origin: &str) -> Result<DofMap, DofMapError> {
        let fail = |problem| DofMapError { origin: origin.into(), problem };
        let map: DofMap = toml::from_str(text).map_err(|e| fail(DofMapProblem::Unreadable(e.to_string())))?;
        if let Some(a) = map.actuator.iter().find(|a| !ACTUATOR_LABELS.contains(&a.label.as_str())) {
            return Err(fail(DofMapProblem::UnknownActuator {
                label: a.label.clone(),
                known: ACTUATOR_LABELS.join(", "),
            }));
        }
        if map.feet.is_empty() || map.seismometer.len() > 4 || map.interferometer.len() > 6 {
            return Err(fail(DofMapProblem::Counts));
        }
        Ok(map)
    }

    /// Reads the DOF map at `path`.
    ///
    /// # Errors
    /// The file cannot be read (or is larger than [`MAX_DOF_MAP_BYTES`]), or as
    /// [`DofMap::parse`].
    pub fn read(path: &Path) -> Result<DofMap, DofMapError> {
        let origin = path.display().to_string();
        let text = mvms_files::bounded::read_text(path, MAX_DOF_MAP_BYTES)
            .map_err(|e| DofMapError { origin: origin.clone(), problem: DofMapProblem::Unreadable(e.to_string()) })?;
        DofMap::parse(&text, &origin)
    }

    /// Every (what, 1-based row) the map names.
    pub fn rows(&self) -> Vec<(String, usize)> {
        let mut rows = Vec::new();
        for a in &self.actuator {
            rows.extend(a.coil.rows().into_iter().map(|r| (format!("actuator {} coil", a.label), r)));
            rows.extend(a.body.rows().into_iter().map(|r| (format!("actuator {} body", a.label), r)));
        }
        for (k, foot) in self.feet.iter().enumerate() {
            rows.extend(foot.iter().map(|&r| (format!("foot {}", k + 1), r)));
        }
        rows.extend(self.top_plate.iter().map(|&r| ("top_plate".to_string(), r)));
        for (what, readings) in self.readings() {
            for reading in readings {
                // A recovered reading names rows of every kind (the feet, modal coordinates): it
                // is no point of its own, so `check` leaves its rows alone.
                let what = match reading {
                    Reading::Row(_) => what.clone(),
                    Reading::Recovered(_) => format!("{RECOVERED}{what}"),
                };
                rows.extend(reading.terms().into_iter().map(|(r, _)| (what.clone(), r)));
            }
        }
        for (k, beam) in self.interferometer.iter().enumerate() {
            let (head, mirror, _) = beam.ends();
            rows.extend(head.rows().into_iter().chain(mirror.rows()).map(|r| (format!("interferometer {}", k + 1), r)));
        }
        for range in &self.modal {
            rows.push(("modal range start".to_string(), range[0]));
            rows.push(("modal range end".to_string(), range[1]));
        }
        rows
    }

    /// The sensors' readings, with what each is.
    pub fn readings(&self) -> Vec<(String, &[Reading])> {
        let mut all: Vec<(String, &[Reading])> = Vec::new();
        if let Some(v) = &self.vibisio {
            all.push(("vibisio".to_string(), v));
        }
        for (k, s) in self.seismometer.iter().enumerate() {
            all.push((format!("seismometer {}", k + 1), s));
        }
        all
    }

    /// The 0-based modal rows.
    pub fn modal_rows(&self) -> Vec<usize> {
        self.modal.iter().flat_map(|r| (r[0] - 1)..r[1]).collect()
    }

    /// Checks the map against matrices of `size` rows: every row it names is one of theirs, and
    /// the rows play one part each where it matters (an actuator pushes between two different
    /// rows, a foot, tied to the ground, is nothing else, a modal row is no physical point, and
    /// a modal range runs forwards); every entry's axis and every recovered reading is well
    /// formed.
    ///
    /// # Errors
    /// The first [`DofMapProblem`] found.
    pub fn check(&self, size: usize) -> Result<(), DofMapProblem> {
        let named = self.rows();
        if let Some((what, row)) = named.iter().find(|(_, row)| *row == 0 || *row > size) {
            return Err(DofMapProblem::OutOfRange { what: what.clone(), row: *row, size });
        }
        for a in &self.actuator {
            if let Some(row) = a.coil.rows().into_iter().find(|r| a.body.rows().contains(r)) {
                return Err(DofMapProblem::SameRow { label: a.label.clone(), row });
            }
            entry_axis(&format!("actuator {}", a.label), [a.coil, a.body], a.axis)?;
        }
        for (k, beam) in self.interferometer.iter().enumerate() {
            let (head, mirror, axis) = beam.ends();
            entry_axis(&format!("interferometer {}", k + 1), [head, mirror], axis)?;
        }
        for (what, readings) in self.readings() {
            for reading in readings {
                reading.check(&what)?;
            }
        }
        if let Some(range) = self.modal.iter().find(|range| range[0] > range[1]) {
            return Err(DofMapProblem::Backwards { first: range[0], last: range[1] });
        }
        let physical = || named.iter().filter(|(what, _)| !what.starts_with("modal") && !what.starts_with(RECOVERED));
        for (k, foot) in self.feet.iter().enumerate() {
            for &row in foot {
                if let Some((what, _)) = physical().find(|(what, r)| *r == row && !what.starts_with("foot")) {
                    return Err(DofMapProblem::FootTwice { row, foot: k + 1, what: what.clone() });
                }
            }
        }
        for range in &self.modal {
            if let Some((what, row)) = physical().find(|(_, r)| (range[0]..=range[1]).contains(r)) {
                let (first, last) = (range[0], range[1]);
                return Err(DofMapProblem::ModalTwice { row: *row, what: what.clone(), first, last });
            }
        }
        Ok(())
    }

    /// The map as TOML, `heading` its first comment line, each key with a comment that says
    /// what it holds, and every number with the digits that read back to the same bits.
    pub fn to_toml(&self, heading: &str) -> String {
        let mut text = format!("# {heading}\n");
        let _ = writeln!(text, "description = {}", quoted(&self.description));
        let feet: Vec<String> = self.feet.iter().map(|f| rows_text(f)).collect();
        let _ = writeln!(
            text,
            "# each foot's x, y, z rows: tied to the ground, driven by the large masses\nfeet = [{}]",
            feet.join(", ")
        );
        let _ = writeln!(
            text,
            "# x, y, z, rx, ry, rz of the top-plate centre, where the IUT acts\ntop_plate = {}",
            rows_text(&self.top_plate)
        );
        if !self.interferometer.is_empty() {
            let beams: Vec<String> = self.interferometer.iter().map(beam_text).collect();
            let _ = writeln!(
                text,
                "# each interferometer's head (VIBISIO) and mirror (MPLAT): rows along its beam, or\n\
                 # their nodes with the beam's axis\ninterferometer = [{}]",
                beams.join(", ")
            );
        }
        if let Some(vibisio) = &self.vibisio {
            let _ = writeln!(
                text,
                "# x, y, z, rx, ry, rz of the VIBISIO's centre: a row each, or the weighted sum of rows\n\
                 # that recovers it\nvibisio = [\n{}]",
                readings_text(vibisio, "    ")
            );
        }
        if !self.seismometer.is_empty() {
            let seismometers: Vec<String> =
                self.seismometer.iter().map(|s| format!("  [\n{}  ],\n", readings_text(s, "    "))).collect();
            let _ = writeln!(
                text,
                "# x, y, z of each seismometer: a row each, or the weighted sum of rows that recovers it\n\
                 seismometer = [\n{}]",
                seismometers.concat()
            );
        }
        if !self.modal.is_empty() {
            let ranges: Vec<String> = self.modal.iter().map(|r| rows_text(r)).collect();
            let _ = writeln!(
                text,
                "# the modal coordinates: inclusive ranges [first, last]\nmodal = [{}]",
                ranges.join(", ")
            );
        }
        for (key, mass) in [("vibisio_mass", &self.vibisio_mass), ("mplat_mass", &self.mplat_mass)] {
            if let Some(mass) = mass {
                let rows: Vec<String> = mass.iter().map(|r| numbers_text(r)).collect();
                let _ = writeln!(
                    text,
                    "\n# rigid-body mass matrix for motions of the top-plate centre (x, y, z, rx, ry, rz)\n{key} = [{}]",
                    rows.join(", ")
                );
            }
        }
        for a in &self.actuator {
            let _ = write!(
                text,
                "\n[[actuator]]\nlabel = {}\ncoil = {}\nbody = {}\n",
                quoted(&a.label),
                point_text(&a.coil),
                point_text(&a.body)
            );
            if let Some(axis) = &a.axis {
                let _ = writeln!(text, "axis = {}", numbers_text(axis));
            }
        }
        text
    }
}

/// The plant's ports as a DOF map gives them.
#[derive(Debug, Clone, PartialEq)]
pub struct MapPorts {
    /// Every port of the MVMS, in the plant file's order; those the map does not give are 0.
    pub ports: Vec<Port>,
    /// The ports the map does not give.
    pub absent: Vec<String>,
    /// For each actuator and interferometer given by nodes, the displacement of its coil or
    /// mirror end along its axis: its port mixes signs, and the geometry needs the end.
    pub ends: Vec<(String, DVector<f64>)>,
}

impl DofMap {
    /// The ports of a plant whose coordinates are `coordinate[row - 1]` for each 1-based row
    /// of the map (the rows themselves, or where a reduction put them), out of `size`.
    /// [`DofMap::check`] must have passed: the rows are in range and the axes well formed.
    pub fn ports(&self, coordinate: &[usize], size: usize) -> MapPorts {
        let unit = |row: usize| {
            let mut e = DVector::zeros(size);
            e[coordinate[row - 1]] = 1.0;
            e
        };
        // A point's displacement along the entry's axis (a single row is along it already).
        let along = |point: Point, axis: Option<Vector3<f64>>| match (point, axis) {
            (Point::Node(rows), Some(axis)) => {
                (0..3).map(|i| unit(rows[i]) * axis[i]).fold(DVector::zeros(size), |sum, v| sum + v)
            }
            (point, _) => unit(point.rows()[0]),
        };
        let axis_of = |what: &str, ends: [Point; 2], axis| entry_axis(what, ends, axis).ok().flatten();
        let read =
            |reading: &Reading| reading.terms().into_iter().fold(DVector::zeros(size), |sum, (r, w)| sum + unit(r) * w);
        let mut given: Vec<(String, Option<DVector<f64>>)> = Vec::new();
        let mut ends = Vec::new();
        for label in ACTUATOR_LABELS {
            let vector = self.actuator.iter().find(|a| a.label == label).map(|a| {
                let axis = axis_of(label, [a.coil, a.body], a.axis);
                if axis.is_some() {
                    ends.push((label.to_string(), along(a.coil, axis)));
                }
                along(a.coil, axis) - along(a.body, axis)
            });
            given.push((label.to_string(), vector));
        }
        for (d, name) in TOP_PLATE_PORTS.iter().enumerate() {
            given.push((name.to_string(), Some(unit(self.top_plate[d]))));
        }
        for (d, name) in VIBISIO_PORTS.iter().enumerate() {
            given.push((name.to_string(), self.vibisio.as_ref().map(|v| read(&v[d]))));
        }
        for (k, name) in SEISMOMETER_PORTS.iter().enumerate() {
            given.push((name.to_string(), self.seismometer.get(k / 3).map(|s| read(&s[k % 3]))));
        }
        for (k, name) in INTERFEROMETER_PORTS.iter().enumerate() {
            let vector = self.interferometer.get(k).map(|beam| {
                let (head, mirror, axis) = beam.ends();
                let axis = axis_of(name, [head, mirror], axis);
                if axis.is_some() {
                    ends.push((name.to_string(), along(mirror, axis)));
                }
                along(mirror, axis) - along(head, axis)
            });
            given.push((name.to_string(), vector));
        }
        let absent = given.iter().filter(|(_, v)| v.is_none()).map(|(name, _)| name.clone()).collect();
        let ports = given
            .into_iter()
            .map(|(name, vector)| Port { name, vector: vector.unwrap_or_else(|| DVector::zeros(size)) })
            .collect();
        MapPorts { ports, absent, ends }
    }

    /// The feet as the plant file's ground groups x, y and z, in the coordinates of
    /// [`DofMap::ports`].
    pub fn ground(&self, coordinate: &[usize]) -> Vec<GroundGroup> {
        ["x", "y", "z"]
            .iter()
            .enumerate()
            .map(|(d, name)| GroundGroup {
                name: (*name).into(),
                rows: self.feet.iter().map(|f| coordinate[f[d] - 1]).collect(),
            })
            .collect()
    }
}

/// A 6x6 matrix as the map's mass entries hold it.
pub fn mass_rows(m: &DMatrix<f64>) -> Option<[[f64; 6]; 6]> {
    (m.shape() == (6, 6)).then(|| std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])))
}

fn quoted(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn rows_text(rows: &[usize]) -> String {
    format!("[{}]", rows.iter().map(usize::to_string).collect::<Vec<_>>().join(", "))
}

/// Numbers with the shortest digits that read back to the same bits (Rust's `{:?}`).
fn numbers_text(values: &[f64]) -> String {
    format!("[{}]", values.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", "))
}

fn point_text(point: &Point) -> String {
    match point {
        Point::Row(r) => r.to_string(),
        Point::Node(rows) => rows_text(rows),
    }
}

fn beam_text(beam: &Beam) -> String {
    match beam {
        Beam::Rows(rows) => rows_text(rows),
        Beam::Nodes { head, mirror, axis } => {
            format!("{{ head = {}, mirror = {}, axis = {} }}", rows_text(head), rows_text(mirror), numbers_text(axis))
        }
    }
}

/// One reading per line, each ending in a comma.
fn readings_text(readings: &[Reading], indent: &str) -> String {
    readings
        .iter()
        .map(|reading| match reading {
            Reading::Row(r) => format!("{indent}{r},\n"),
            Reading::Recovered(Recovery { rows, weights }) => {
                format!("{indent}{{ rows = {}, weights = {} }},\n", rows_text(rows), numbers_text(weights))
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> DofMap {
        DofMap {
            description: "a \"test\" plant".into(),
            actuator: vec![
                Actuator { label: ACTUATOR_LABELS[0].into(), coil: Point::Row(1), body: Point::Row(2), axis: None },
                Actuator {
                    label: ACTUATOR_LABELS[1].into(),
                    coil: Point::Node([3, 4, 5]),
                    body: Point::Node([6, 7, 8]),
                    axis: Some([0.1, -0.7, 1.0 / 3.0]),
                },
            ],
            feet: vec![[20, 21, 22], [23, 24, 25]],
            top_plate: [9, 10, 11, 12, 13, 14],
            vibisio: Some(std::array::from_fn(|k| {
                if k == 0 {
                    Reading::Recovered(Recovery { rows: vec![20, 40], weights: vec![0.25, -1e-17] })
                } else {
                    Reading::Row(14 + k)
                }
            })),
            seismometer: vec![[Reading::Row(30), Reading::Row(31), Reading::Row(32)]],
            interferometer: vec![
                Beam::Rows([15, 9]),
                Beam::Nodes { head: [3, 4, 5], mirror: [9, 10, 11], axis: [1.0, 0.0, 0.0] },
            ],
            modal: vec![[40, 45]],
            vibisio_mass: Some(std::array::from_fn(|i| std::array::from_fn(|j| (i * 6 + j) as f64 * 0.1))),
            mplat_mass: None,
        }
    }

    #[test]
    fn what_the_writer_writes_the_reader_reads_to_the_bit() {
        let map = sample();
        let text = map.to_toml("a test map");
        assert!(text.starts_with("# a test map\n"));
        assert_eq!(DofMap::parse(&text, "written").unwrap(), map);
        assert_eq!(map.check(45), Ok(()));
    }

    #[test]
    fn a_row_outside_the_matrices_is_named_with_its_part() {
        let e = sample().check(44).unwrap_err();
        assert_eq!(e.to_string(), "modal range end names row 45, but the matrices have rows 1 to 44");
    }

    #[test]
    fn each_refusal_of_the_roles_says_which_entry_and_why() {
        let mut same = sample();
        same.actuator[0].body = Point::Row(1);
        assert!(matches!(same.check(45), Err(DofMapProblem::SameRow { row: 1, .. })));
        let mut no_axis = sample();
        no_axis.actuator[1].axis = None;
        assert!(matches!(no_axis.check(45), Err(DofMapProblem::NeedsAxis { .. })));
        let mut flat = sample();
        flat.actuator[1].axis = Some([0.0; 3]);
        assert!(matches!(flat.check(45), Err(DofMapProblem::NoDirection { .. })));
        let mut mixed = sample();
        mixed.actuator[1].body = Point::Row(6);
        assert!(matches!(mixed.check(45), Err(DofMapProblem::MixedEnds { .. })));
        let mut along = sample();
        along.actuator[0].axis = Some([1.0, 0.0, 0.0]);
        assert!(matches!(along.check(45), Err(DofMapProblem::AxisOnRows { .. })));
        let mut short = sample();
        short.seismometer[0][1] = Reading::Recovered(Recovery { rows: vec![1, 2], weights: vec![1.0] });
        let e = short.check(45).unwrap_err().to_string();
        assert_eq!(
            e,
            "seismometer 1: a recovered reading needs as many weights as rows, and at least one (2 rows, 1 weights)"
        );
        let mut backwards = sample();
        backwards.modal = vec![[45, 40]];
        assert_eq!(backwards.check(45), Err(DofMapProblem::Backwards { first: 45, last: 40 }));
        let mut foot = sample();
        foot.top_plate[0] = 20;
        let e = foot.check(45).unwrap_err().to_string();
        assert_eq!(e, "row 20 is foot 1 (tied to the ground) and also top_plate");
        let mut modal = sample();
        modal.seismometer[0][0] = Reading::Row(41);
        let e = modal.check(45).unwrap_err().to_string();
        assert_eq!(e, "row 41 is seismometer 1 and also in the modal range [40, 45]");
    }

    #[test]
    fn the_reader_refuses_foreign_labels_counts_and_keys_naming_the_file() {
        let mut text = sample().to_toml("m");
        text = text.replace(ACTUATOR_LABELS[0], "ACT_NOWHERE");
        let e = DofMap::parse(&text, "m.toml").unwrap_err();
        assert!(e.to_string().starts_with("m.toml: actuator label \"ACT_NOWHERE\" is not one of the MVMS actuators"));
        let e = DofMap::parse("feet = [[1, 2, 3]]\ntop_plate = [4, 5, 6, 7, 8, 9]\nextra = 1\n", "m.toml").unwrap_err();
        assert!(matches!(e.problem, DofMapProblem::Unreadable(ref why) if why.contains("extra")), "{e}");
        let seven = format!(
            "feet = [[1, 2, 3]]\ntop_plate = [4, 5, 6, 7, 8, 9]\ninterferometer = [{}]\n",
            ["[1, 2]"; 7].join(", ")
        );
        assert_eq!(DofMap::parse(&seven, "m.toml").unwrap_err().problem, DofMapProblem::Counts);
    }

    #[test]
    fn ports_follow_the_map_through_the_coordinates_and_name_what_is_absent() {
        let map = sample();
        // A reduction that keeps the rows in reverse order.
        let size = 45;
        let coordinate: Vec<usize> = (0..size).rev().collect();
        let MapPorts { ports, absent, ends } = map.ports(&coordinate, size);
        let port = |name: &str| &ports.iter().find(|p| p.name == name).unwrap().vector;
        let at = |row: usize| coordinate[row - 1];
        // An actuator of single rows: +1 at the coil, -1 at the body.
        let first = port(ACTUATOR_LABELS[0]);
        assert_eq!((first[at(1)], first[at(2)], first.sum()), (1.0, -1.0, 0.0));
        // One of nodes: the coil's minus the body's displacement along the unit axis.
        let axis = Vector3::new(0.1, -0.7, 1.0 / 3.0).normalize();
        let second = port(ACTUATOR_LABELS[1]);
        for i in 0..3 {
            assert_eq!(second[at(3 + i)], axis[i]);
            assert_eq!(second[at(6 + i)], -axis[i]);
        }
        assert_eq!(
            ends.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
            [ACTUATOR_LABELS[1], INTERFEROMETER_PORTS[1]]
        );
        // A recovered reading: its weights at its rows.
        let x = port(VIBISIO_PORTS[0]);
        assert_eq!((x[at(20)], x[at(40)]), (0.25, -1e-17));
        // A beam of rows: mirror minus head.
        let beam = port(INTERFEROMETER_PORTS[0]);
        assert_eq!((beam[at(9)], beam[at(15)]), (1.0, -1.0));
        // What the map leaves out reads 0 and is named.
        let expected: Vec<String> = ACTUATOR_LABELS[2..]
            .iter()
            .chain(&SEISMOMETER_PORTS[3..])
            .chain(&INTERFEROMETER_PORTS[2..])
            .map(|s| s.to_string())
            .collect();
        assert_eq!(absent, expected);
        assert!(absent.iter().all(|name| port(name).iter().all(|&v| v == 0.0)));
        let ground = map.ground(&coordinate);
        assert_eq!(ground[1].rows, [at(21), at(24)]);
    }

    #[test]
    fn a_port_vector_reads_as_its_row_or_as_its_weighted_sum() {
        assert_eq!(Reading::of_vector(&[0.0, 1.0, 0.0]), Reading::Row(2));
        let sum = Reading::of_vector(&[0.5, 0.0, -2.0]);
        assert_eq!(sum, Reading::Recovered(Recovery { rows: vec![1, 3], weights: vec![0.5, -2.0] }));
        assert_eq!(Reading::of_vector(&[0.0, -1.0]).terms(), [(2, -1.0)]);
    }
}
