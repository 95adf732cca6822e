//! Output: one ParaView `.vtu` file per frame plus a `.pvd` collection, so ParaView opens the
//! whole run as a time series; and [`Csv`] files for probes and samples.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, IOBuffer, PolyDataPiece, UnstructuredGridPiece,
    Version, VertexNumbers, Vtk,
};

use crate::dim::{to_3d, Vector};
use crate::error::{Result, SphError};
use crate::particles::Particles;

/// Writes the live particles to one XML `.vtu` file: points padded to 3 components, one vertex
/// cell each, and point data velocity, density, pressure, life status code, id, mass, h, material
/// and group.
pub fn write_vtu<const D: usize>(path: &Path, particles: &Particles<D>) -> Result<()> {
    let idx: Vec<usize> = particles.alive_indices().collect();
    let n = idx.len();
    let mut points = Vec::with_capacity(3 * n);
    let mut vel = Vec::with_capacity(3 * n);
    for &i in &idx {
        points.extend_from_slice(&to_3d(&particles.pos()[i]));
        vel.extend_from_slice(&to_3d(&particles.vel()[i]));
    }
    let scalar = |name: &str, data: IOBuffer| Attribute::scalars(name, 1).with_data(data);
    let pick = |v: &[f64]| -> Vec<f64> { idx.iter().map(|&i| v[i]).collect() };
    let point_data = vec![
        Attribute::vectors("velocity").with_data(IOBuffer::new(vel)),
        scalar("density", IOBuffer::new(pick(particles.rho()))),
        scalar("pressure", IOBuffer::new(pick(particles.p()))),
        scalar("status", IOBuffer::new(idx.iter().map(|&i| particles.status()[i].code()).collect::<Vec<i32>>())),
        scalar("id", IOBuffer::new(idx.iter().map(|&i| particles.id()[i]).collect::<Vec<u64>>())),
        scalar("mass", IOBuffer::new(pick(particles.mass()))),
        scalar("h", IOBuffer::new(pick(particles.h()))),
        scalar("material", IOBuffer::new(idx.iter().map(|&i| particles.material()[i] as u32).collect::<Vec<u32>>())),
        scalar("group", IOBuffer::new(idx.iter().map(|&i| particles.group()[i]).collect::<Vec<u32>>())),
    ];
    export_points(path, "sphkit particles", points, point_data)
}

/// Writes points with named fields to one XML `.vtu` file (one vertex cell each), for what is
/// measured at places rather than carried by particles: wall shear sites, probes. Each scalar
/// field has one value per point, each vector field one vector per point (a missing value, such
/// as a site without a fit, is written as NaN, which ParaView leaves blank).
pub fn write_points_vtu<const D: usize>(
    path: &Path,
    points: &[Vector<D>],
    scalars: &[(&str, Vec<f64>)],
    vectors: &[(&str, Vec<Vector<D>>)],
) -> Result<()> {
    let n = points.len();
    for (name, len) in scalars.iter().map(|(k, v)| (k, v.len())).chain(vectors.iter().map(|(k, v)| (k, v.len()))) {
        if len != n {
            return Err(SphError::Output(format!("{}: field {name} has {len} values for {n} points", path.display())));
        }
    }
    let flat = |v: &[Vector<D>]| -> Vec<f64> { v.iter().flat_map(to_3d).collect() };
    let mut data: Vec<Attribute> =
        vectors.iter().map(|(name, v)| Attribute::vectors(*name).with_data(IOBuffer::new(flat(v)))).collect();
    data.extend(scalars.iter().map(|(name, v)| Attribute::scalars(*name, 1).with_data(IOBuffer::new(v.clone()))));
    export_points(path, "sphkit points", flat(points), data)
}

/// Writes a triangulated surface with named fields to one XML `.vtp` file (VTK PolyData), for
/// maps on a surface (the wall shear statistics of a vessel's wall) that ParaView shades over
/// it: `vertices`, triangles as three vertex indices each, scalar fields with one value per
/// vertex (`point_scalars`) or per triangle (`cell_scalars`), NaN where a value is missing.
///
/// Fails with [`SphError::Output`] naming the problem for a field of the wrong length, a
/// triangle that names a vertex that is not there, or a file that cannot be written.
pub fn write_surface_vtp(
    path: &Path,
    vertices: &[Vector<3>],
    triangles: &[[u32; 3]],
    point_scalars: &[(&str, Vec<f64>)],
    cell_scalars: &[(&str, Vec<f64>)],
) -> Result<()> {
    let bad = |what: String| SphError::Output(format!("{}: {what}", path.display()));
    let (n, m) = (vertices.len(), triangles.len());
    for (fields, count, of) in [(point_scalars, n, "vertices"), (cell_scalars, m, "triangles")] {
        if let Some((name, v)) = fields.iter().find(|(_, v)| v.len() != count) {
            return Err(bad(format!("field {name} has {} values for {count} {of}", v.len())));
        }
    }
    if let Some((t, tri)) = triangles.iter().enumerate().find(|(_, t)| t.iter().any(|&v| v as usize >= n)) {
        return Err(bad(format!("triangle {t} names vertex {} of {n}", tri.iter().max().unwrap_or(&0))));
    }
    let scalars = |fields: &[(&str, Vec<f64>)]| -> Vec<Attribute> {
        fields.iter().map(|(name, v)| Attribute::scalars(*name, 1).with_data(IOBuffer::new(v.clone()))).collect()
    };
    let vtk = Vtk {
        version: Version::new((1, 0)),
        title: "sphkit surface".into(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(PolyDataPiece {
            points: IOBuffer::new(vertices.iter().flat_map(|v| [v[0], v[1], v[2]]).collect::<Vec<f64>>()),
            verts: None,
            lines: None,
            polys: Some(VertexNumbers::XML {
                connectivity: triangles.iter().flat_map(|t| t.map(u64::from)).collect(),
                offsets: (1..=m as u64).map(|k| 3 * k).collect(),
            }),
            strips: None,
            data: Attributes { point: scalars(point_scalars), cell: scalars(cell_scalars) },
        }),
    };
    vtk.export(path).map_err(|e| bad(format!("{e:?}")))
}

/// One vertex cell per point of `points` (flattened, 3 components each).
fn export_points(path: &Path, title: &str, points: Vec<f64>, point_data: Vec<Attribute>) -> Result<()> {
    let n = points.len() / 3;
    let vtk = Vtk {
        version: Version::new((1, 0)),
        title: title.into(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: IOBuffer::new(points),
            cells: Cells {
                cell_verts: VertexNumbers::XML {
                    connectivity: (0..n as u64).collect(),
                    offsets: (1..=n as u64).collect(),
                },
                types: vec![CellType::Vertex; n],
            },
            data: Attributes { point: point_data, cell: Vec::new() },
        }),
    };
    vtk.export(path).map_err(|e| SphError::Output(format!("{}: {e:?}", path.display())))
}

/// A series of `.vtu` frames in one folder, indexed by a `.pvd` file rewritten after every frame
/// so that a run stopped early still opens in ParaView. It serialises, so that a run kept in
/// checkpoints (see [`crate::checkpoint`]) can carry its series along and append to it.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct VtkSeries {
    dir: PathBuf,
    name: String,
    frames: Vec<(f64, String)>,
}

impl VtkSeries {
    /// Creates the folder (if needed) for frames named `NAME_00000.vtu` and `NAME.pvd`.
    pub fn new(dir: impl AsRef<Path>, name: &str) -> Result<Self> {
        let dir = dir.as_ref().to_path_buf();
        std::fs::create_dir_all(&dir).map_err(|e| SphError::Output(format!("{}: {e}", dir.display())))?;
        Ok(Self { dir, name: name.to_string(), frames: Vec::new() })
    }

    /// Writes one frame at simulated time `time` and updates the `.pvd`; returns the frame's path.
    pub fn write<const D: usize>(&mut self, particles: &Particles<D>, time: f64) -> Result<PathBuf> {
        let file = format!("{}_{:05}.vtu", self.name, self.frames.len());
        let path = self.dir.join(&file);
        write_vtu(&path, particles)?;
        self.frames.push((time, file));
        let mut pvd = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n");
        for (t, f) in &self.frames {
            let _ = writeln!(pvd, "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{f}\"/>");
        }
        pvd.push_str("  </Collection>\n</VTKFile>\n");
        let pvd_path = self.dir.join(format!("{}.pvd", self.name));
        std::fs::write(&pvd_path, pvd).map_err(|e| SphError::Output(format!("{}: {e}", pvd_path.display())))?;
        Ok(path)
    }

    /// Number of frames written.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// Whether no frame was written yet.
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// Path of the `.pvd` collection.
    pub fn pvd_path(&self) -> PathBuf {
        self.dir.join(format!("{}.pvd", self.name))
    }
}

/// A CSV file written row by row, for probes and samples: a header of column names, then rows
/// of as many values. Errors name the file; [`Csv::finish`] flushes it and reports a failed
/// write (a dropped `Csv` flushes too, but silently).
#[derive(Debug)]
pub struct Csv {
    file: std::io::BufWriter<std::fs::File>,
    path: PathBuf,
    columns: usize,
}

impl Csv {
    /// Creates `path` (and its folder) and writes the header.
    pub fn create(path: impl AsRef<Path>, header: &[&str]) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let err = |e: std::io::Error| SphError::Output(format!("{}: {e}", path.display()));
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(err)?;
        }
        let file = std::io::BufWriter::new(std::fs::File::create(&path).map_err(err)?);
        let mut csv = Self { file, path, columns: header.len() };
        csv.line(&header.join(","))?;
        Ok(csv)
    }

    /// Writes one row; refused with [`SphError::Output`] when it has not as many values as the
    /// header has columns.
    pub fn row<T: std::fmt::Display>(&mut self, values: &[T]) -> Result<()> {
        if values.len() != self.columns {
            return Err(SphError::Output(format!(
                "{}: a row of {} values under a header of {} columns",
                self.path.display(),
                values.len(),
                self.columns
            )));
        }
        let text: Vec<String> = values.iter().map(|v| v.to_string()).collect();
        self.line(&text.join(","))
    }

    fn line(&mut self, text: &str) -> Result<()> {
        use std::io::Write as _;
        writeln!(self.file, "{text}").map_err(|e| SphError::Output(format!("{}: {e}", self.path.display())))
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes the file.
    pub fn finish(mut self) -> Result<PathBuf> {
        use std::io::Write as _;
        self.file.flush().map_err(|e| SphError::Output(format!("{}: {e}", self.path.display())))?;
        Ok(self.path)
    }
}
