//! Triangulated surfaces (STL) for generating particles in vessels of real shape.
//!
//! A [`TriMesh`] is a closed surface split into named **patches**: the vessel wall and the caps
//! that close its inlets and outlets. ASCII STL files carry the patch names as the names of
//! their `solid … endsolid` blocks (one block per patch, the convention of OpenFOAM's
//! multi-region STL files); a binary STL file holds one patch, named by the caller.
//!
//! Queries (distance to the nearest triangle of a patch, inside/outside) go through a uniform
//! grid of triangle bounding boxes, built once when the mesh is made.

use std::collections::HashMap;
use std::io::Write;
use std::path::Path;

use sphkit::Vector;
use sphkit::{Result, SphError};

/// A triangle by its three corners.
pub type Triangle = [Vector<3>; 3];

/// A closed triangulated surface made of named patches, with a search grid.
#[derive(Debug, Clone)]
pub struct TriMesh {
    triangles: Vec<Triangle>,
    patch_of: Vec<usize>,
    patches: Vec<String>,
    lo: Vector<3>,
    hi: Vector<3>,
    cell: f64,
    grid: HashMap<[i64; 3], Vec<u32>>,
    // Triangles by their (y, z) footprint, for rays cast along +x.
    columns: HashMap<[i64; 2], Vec<u32>>,
}

/// The triangles of some patches of a [`TriMesh`] with their corners shared: a surface to put
/// fields on (vertex and face values) and write for ParaView ([`IndexedSurface::write_vtp`]).
#[derive(Debug, Clone, PartialEq)]
pub struct IndexedSurface {
    /// The corners, each once.
    pub vertices: Vec<Vector<3>>,
    /// Each face's corners, as indices into `vertices`.
    pub faces: Vec<[u32; 3]>,
    /// Each face's triangle in the mesh ([`TriMesh::triangles`]).
    pub triangles: Vec<usize>,
}

impl IndexedSurface {
    /// The centroid of each face.
    pub fn centroids(&self) -> Vec<Vector<3>> {
        self.faces.iter().map(|f| f.iter().map(|&v| self.vertices[v as usize]).sum::<Vector<3>>() / 3.0).collect()
    }

    /// Writes the surface with fields per vertex and per face to one `.vtp` file
    /// ([`sphkit::output::write_surface_vtp`]).
    pub fn write_vtp(
        &self,
        path: &Path,
        vertex_fields: &[(&str, Vec<f64>)],
        face_fields: &[(&str, Vec<f64>)],
    ) -> Result<()> {
        sphkit::output::write_surface_vtp(path, &self.vertices, &self.faces, vertex_fields, face_fields)
    }
}

/// Values at `targets` from values at scattered `sources` (wall shear sites, say): at each
/// target the Shepard average `Σ w_k f_k / Σ w_k` over the sources within `radius` that have a
/// value, with the Wendland weight `w = (1 − q)⁴ (1 + 4q)`, `q = d / radius`; NaN where none is in
/// reach (ParaView leaves it blank). Sources are binned once in cells of the radius.
///
/// Fails if `values` and `sources` differ in length or `radius` is not positive and finite.
pub fn scattered_average(
    targets: &[Vector<3>],
    sources: &[Vector<3>],
    values: &[Option<f64>],
    radius: f64,
) -> Result<Vec<f64>> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(SphError::param("interpolation radius", radius, "must be positive and finite"));
    }
    if values.len() != sources.len() {
        return Err(SphError::param(
            "interpolated values",
            values.len() as f64,
            format!("has one entry per source: {} sources", sources.len()),
        ));
    }
    let cell = |x: &Vector<3>| -> [i64; 3] { std::array::from_fn(|k| (x[k] / radius).floor() as i64) };
    let mut bins: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    for (k, x) in sources.iter().enumerate() {
        if values[k].is_some_and(f64::is_finite) && x.iter().all(|c| c.is_finite()) {
            bins.entry(cell(x)).or_default().push(k as u32);
        }
    }
    Ok(targets
        .iter()
        .map(|x| {
            let c = cell(x);
            let (mut sw, mut sum) = (0.0, 0.0);
            for off in 0..27 {
                let key = [c[0] + off % 3 - 1, c[1] + (off / 3) % 3 - 1, c[2] + off / 9 - 1];
                for &k in bins.get(&key).map_or(&[][..], |v| v.as_slice()) {
                    let q = (sources[k as usize] - x).norm() / radius;
                    if q < 1.0 {
                        let w = (1.0 - q).powi(4) * (1.0 + 4.0 * q);
                        sw += w;
                        sum += w * values[k as usize].unwrap_or(0.0);
                    }
                }
            }
            if sw > 0.0 {
                sum / sw
            } else {
                f64::NAN
            }
        })
        .collect())
}

/// A flat cap (inlet or outlet) summarised as a disc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    /// Area-weighted centroid of the cap.
    pub centre: Vector<3>,
    /// Unit normal pointing out of the enclosed volume.
    pub normal: Vector<3>,
    /// Largest distance of a corner from the centre, in the cap's plane.
    pub radius: f64,
    /// Area of the cap.
    pub area: f64,
}

/// Refuses a surface with an edge that bounds an odd number of triangles (see [`TriMesh::new`]).
fn check_closed(patches: &[(String, Vec<Triangle>)]) -> Result<()> {
    // Adding 0.0 turns −0.0 into +0.0, so that the two spellings of zero are one corner.
    let key = |v: &Vector<3>| [(v[0] + 0.0).to_bits(), (v[1] + 0.0).to_bits(), (v[2] + 0.0).to_bits()];
    // Per edge (its corners' keys, in order): how many triangles it bounds, and the patch,
    // triangle and corners of the first, to name it.
    type Corner = [u64; 3];
    type FirstUse<'a> = (usize, &'a str, usize, [Vector<3>; 2]);
    let mut edges: HashMap<(Corner, Corner), FirstUse> = HashMap::new();
    for (name, tris) in patches {
        for (t, tri) in tris.iter().enumerate() {
            if tri.iter().any(|v| v.iter().any(|c| !c.is_finite())) {
                continue; // refused with its name by the caller
            }
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let (ka, kb) = (key(&a), key(&b));
                if ka == kb {
                    continue;
                }
                let e = if ka < kb { (ka, kb) } else { (kb, ka) };
                edges.entry(e).or_insert((0, name.as_str(), t, [a, b])).0 += 1;
            }
        }
    }
    let open = edges.values().filter(|e| e.0 % 2 == 1).min_by(|a, b| (a.1, a.2).cmp(&(b.1, b.2)));
    if let Some((n, name, t, [a, b])) = open {
        let count = edges.values().filter(|e| e.0 % 2 == 1).count();
        return Err(input_error(
            name,
            format!(
                "the surface is not closed: the edge {:?}–{:?} of triangle {t} bounds {n} triangle(s) ({count} open \
                 edges in all); a missing face would make the inside/outside test answer wrongly",
                a.as_slice(),
                b.as_slice()
            ),
        ));
    }
    Ok(())
}

fn input_error(source: &str, reason: impl Into<String>) -> SphError {
    SphError::Input { input: source.into(), reason: reason.into() }
}

impl TriMesh {
    /// A mesh from `(patch name, triangles)` pairs; patches of the same name are merged.
    ///
    /// Fails if there is no triangle, if a corner is not finite, if every triangle is
    /// degenerate, or if the surface is not closed (an edge bounds an odd number of triangles:
    /// a missing face, which would make [`TriMesh::contains`] answer wrongly), naming an open
    /// edge. Edges are matched by their corners' exact coordinates, as the triangles of one
    /// exported surface share them. Zero-area triangles (common in exported STL files) count
    /// for closedness and are then dropped: they bound nothing.
    pub fn new(patches: Vec<(String, Vec<Triangle>)>) -> Result<Self> {
        check_closed(&patches)?;
        let mut names: Vec<String> = Vec::new();
        let mut triangles = Vec::new();
        let mut patch_of = Vec::new();
        for (name, tris) in patches {
            let k = match names.iter().position(|n| *n == name) {
                Some(k) => k,
                None => {
                    names.push(name.clone());
                    names.len() - 1
                }
            };
            for (t, tri) in tris.into_iter().enumerate() {
                if tri.iter().any(|v| v.iter().any(|c| !c.is_finite())) {
                    return Err(input_error(&name, format!("triangle {t} has a corner that is not finite: {tri:?}")));
                }
                if (tri[1] - tri[0]).cross(&(tri[2] - tri[0])).norm() > 0.0 {
                    triangles.push(tri);
                    patch_of.push(k);
                }
            }
        }
        if triangles.is_empty() {
            return Err(SphError::Empty("triangles of the surface mesh (all missing or of zero area)".into()));
        }
        let (mut lo, mut hi) = (Vector::<3>::repeat(f64::INFINITY), Vector::<3>::repeat(f64::NEG_INFINITY));
        let mut edge = 0.0;
        for t in &triangles {
            for v in t {
                lo = lo.inf(v);
                hi = hi.sup(v);
            }
            edge += (t[1] - t[0]).norm() + (t[2] - t[1]).norm() + (t[0] - t[2]).norm();
        }
        // Cells of about two mean edges keep a few triangles per cell.
        let cell = (2.0 * edge / (3.0 * triangles.len() as f64)).max(1e-12 * (hi - lo).norm());
        let mut mesh =
            Self { triangles, patch_of, patches: names, lo, hi, cell, grid: HashMap::new(), columns: HashMap::new() };
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let (a, b) =
                (mesh.cell_of(&tri[0].inf(&tri[1]).inf(&tri[2])), mesh.cell_of(&tri[0].sup(&tri[1]).sup(&tri[2])));
            for i in a[0]..=b[0] {
                for j in a[1]..=b[1] {
                    for k in a[2]..=b[2] {
                        mesh.grid.entry([i, j, k]).or_default().push(t as u32);
                    }
                }
            }
            for j in a[1]..=b[1] {
                for k in a[2]..=b[2] {
                    mesh.columns.entry([j, k]).or_default().push(t as u32);
                }
            }
        }
        Ok(mesh)
    }

    fn cell_of(&self, x: &Vector<3>) -> [i64; 3] {
        std::array::from_fn(|k| ((x[k] - self.lo[k]) / self.cell).floor() as i64)
    }

    /// Reads an STL file, ASCII or binary. ASCII `solid` blocks become patches named after the
    /// block (merged by name); a binary file is one patch named after the file's stem.
    pub fn read_stl(path: &Path) -> Result<Self> {
        Self::read_stl_files(&[path])
    }

    /// Reads several STL files into one mesh (for example one binary file per patch).
    pub fn read_stl_files(paths: &[impl AsRef<Path>]) -> Result<Self> {
        let mut patches = Vec::new();
        for path in paths {
            let path = path.as_ref();
            let bytes = std::fs::read(path).map_err(|e| input_error(&path.display().to_string(), e.to_string()))?;
            let stem = path.file_stem().map_or("surface".to_string(), |s| s.to_string_lossy().into_owned());
            patches.extend(parse_stl(&bytes, &path.display().to_string(), &stem)?);
        }
        Self::new(patches)
    }

    /// Writes the mesh as ASCII STL, one `solid` block per patch, normals from the corner order.
    pub fn write_stl(&self, path: &Path) -> Result<()> {
        let err = |e: std::io::Error| SphError::Output(format!("{}: {e}", path.display()));
        let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(err)?);
        for (k, name) in self.patches.iter().enumerate() {
            writeln!(f, "solid {name}").map_err(err)?;
            for (_, tri) in self.triangles.iter().enumerate().filter(|(t, _)| self.patch_of[*t] == k) {
                let n = (tri[1] - tri[0]).cross(&(tri[2] - tri[0])).normalize();
                writeln!(f, "  facet normal {:e} {:e} {:e}\n    outer loop", n[0], n[1], n[2]).map_err(err)?;
                for v in tri {
                    writeln!(f, "      vertex {:e} {:e} {:e}", v[0], v[1], v[2]).map_err(err)?;
                }
                writeln!(f, "    endloop\n  endfacet").map_err(err)?;
            }
            writeln!(f, "endsolid {name}").map_err(err)?;
        }
        f.flush().map_err(err)
    }

    /// The triangles of the patches for which `keep(patch)` holds, with their corners shared
    /// (matched by their exact coordinates, as [`TriMesh::new`] matches edges).
    pub fn indexed(&self, keep: impl Fn(usize) -> bool) -> IndexedSurface {
        let key = |v: &Vector<3>| [(v[0] + 0.0).to_bits(), (v[1] + 0.0).to_bits(), (v[2] + 0.0).to_bits()];
        let mut index: HashMap<[u64; 3], u32> = HashMap::new();
        let mut surface = IndexedSurface { vertices: Vec::new(), faces: Vec::new(), triangles: Vec::new() };
        for (t, tri) in self.triangles.iter().enumerate().filter(|(t, _)| keep(self.patch_of[*t])) {
            let face = tri.map(|v| {
                *index.entry(key(&v)).or_insert_with(|| {
                    surface.vertices.push(v);
                    (surface.vertices.len() - 1) as u32
                })
            });
            surface.faces.push(face);
            surface.triangles.push(t);
        }
        surface
    }

    /// Patch names, in order of first appearance.
    pub fn patches(&self) -> &[String] {
        &self.patches
    }

    /// Index of the patch called `name`.
    pub fn patch_index(&self, name: &str) -> Option<usize> {
        self.patches.iter().position(|n| n == name)
    }

    /// All triangles.
    pub fn triangles(&self) -> &[Triangle] {
        &self.triangles
    }

    /// Patch of triangle `t`.
    pub fn patch_of(&self, t: usize) -> usize {
        self.patch_of[t]
    }

    /// Axis-aligned bounding box (min, max).
    pub fn bounds(&self) -> (Vector<3>, Vector<3>) {
        (self.lo, self.hi)
    }

    /// Nearest triangle of the patches for which `keep(patch)` holds, within `reach` of `x`:
    /// `(distance, triangle)`, or `None` if none is that close.
    pub fn nearest(&self, x: &Vector<3>, reach: f64, keep: impl Fn(usize) -> bool) -> Option<(f64, usize)> {
        // Search a growing box: a hit within the box's half-width r is the nearest, since every
        // triangle closer than r is registered in a cell of the box.
        let mut r = self.cell.min(reach);
        loop {
            let best = self.nearest_in_box(x, r, &keep);
            if best.is_some() || r >= reach {
                return best.filter(|&(d, _)| d <= reach);
            }
            r = (2.0 * r).min(reach);
        }
    }

    fn nearest_in_box(&self, x: &Vector<3>, reach: f64, keep: &impl Fn(usize) -> bool) -> Option<(f64, usize)> {
        let (a, b) = (self.cell_of(&x.add_scalar(-reach)), self.cell_of(&x.add_scalar(reach)));
        let mut best: Option<(f64, usize)> = None;
        for i in a[0]..=b[0] {
            for j in a[1]..=b[1] {
                for k in a[2]..=b[2] {
                    for &t in self.grid.get(&[i, j, k]).map_or(&[][..], |v| v.as_slice()) {
                        let t = t as usize;
                        if !keep(self.patch_of[t]) {
                            continue;
                        }
                        let d = (closest_point(x, &self.triangles[t]) - x).norm();
                        if d <= reach && best.is_none_or(|(bd, _)| d < bd) {
                            best = Some((d, t));
                        }
                    }
                }
            }
        }
        best
    }

    /// Whether `x` lies inside the closed surface: the parity of the crossings of a ray cast
    /// along +x. The ray is nudged off the lattice by a tiny irrational offset so that points
    /// of a regular lattice do not hit edges and corners exactly.
    pub fn contains(&self, x: &Vector<3>) -> bool {
        if (0..3).any(|k| x[k] < self.lo[k] || x[k] > self.hi[k]) {
            return false;
        }
        let scale = (self.hi - self.lo).norm();
        let (y, z) = (x[1] + 1.234_567_3e-7 * scale, x[2] + 7.654_321_1e-8 * scale);
        let c = self.cell_of(&Vector::<3>::new(x[0], y, z));
        let mut crossings = 0usize;
        for &t in self.columns.get(&[c[1], c[2]]).map_or(&[][..], |v| v.as_slice()) {
            let [p, q, r] = self.triangles[t as usize];
            // Barycentric coordinates of (y, z) in the triangle's (y, z) projection.
            let det = (q[1] - p[1]) * (r[2] - p[2]) - (r[1] - p[1]) * (q[2] - p[2]);
            if det == 0.0 {
                continue;
            }
            let u = ((y - p[1]) * (r[2] - p[2]) - (r[1] - p[1]) * (z - p[2])) / det;
            let v = ((q[1] - p[1]) * (z - p[2]) - (y - p[1]) * (q[2] - p[2])) / det;
            if u < 0.0 || v < 0.0 || u + v > 1.0 {
                continue;
            }
            let hit = p[0] + u * (q[0] - p[0]) + v * (r[0] - p[0]);
            if hit > x[0] {
                crossings += 1;
            }
        }
        crossings % 2 == 1
    }

    /// Summarises patch `k` (a flat cap) as a disc whose normal points out of the enclosed
    /// volume. Fails if the patch is not flat to within 1 % of its radius.
    pub fn disc(&self, k: usize) -> Result<Disc> {
        let name = self.patches.get(k).ok_or_else(|| SphError::Empty(format!("patch {k} of the surface mesh")))?;
        let tris: Vec<&Triangle> =
            self.triangles.iter().enumerate().filter(|(t, _)| self.patch_of[*t] == k).map(|(_, t)| t).collect();
        let mut area = 0.0;
        let mut centre = Vector::<3>::zeros();
        let mut normal = Vector::<3>::zeros();
        for t in &tris {
            let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
            // Corner order may differ between triangles of a carelessly written file: align
            // each with the first before summing.
            let n = if normal.dot(&n) < 0.0 { -n } else { n };
            let a = 0.5 * n.norm();
            area += a;
            centre += (t[0] + t[1] + t[2]) * (a / 3.0);
            normal += n;
        }
        centre /= area;
        let mut normal = normal.normalize();
        let mut radius = 0.0f64;
        let mut off_plane = 0.0f64;
        for t in &tris {
            for v in t.iter() {
                let d = v - centre;
                let along = d.dot(&normal);
                off_plane = off_plane.max(along.abs());
                radius = radius.max((d - normal * along).norm());
            }
        }
        if off_plane > 0.01 * radius {
            return Err(input_error(
                name,
                format!("cap is not flat: corners lie up to {off_plane:e} off its plane (radius {radius:e})"),
            ));
        }
        // Outward: a step off the cap along the normal must leave the enclosed volume.
        let step = 1e-3 * radius;
        if self.contains(&(centre + normal * step)) {
            normal = -normal;
        }
        if self.contains(&(centre + normal * step)) || !self.contains(&(centre - normal * step)) {
            return Err(input_error(name, "the cap does not close the surface (both sides are inside or outside)"));
        }
        Ok(Disc { centre, normal, radius, area })
    }
}

/// Triangulates the surface `f = 0` of an implicit solid (`f < 0` inside) sampled on a grid of
/// spacing `spacing` over the box `[lo, hi]`, by marching tetrahedra (each cell split into six
/// tetrahedra around its main diagonal, so that neighbouring cells share their faces' edges and
/// the surface closes); each crossing is found by bisection on `f`. Triangles are oriented with normals towards `f > 0`. The solid must lie
/// inside the box for the surface to close.
pub fn triangulate_implicit(
    f: impl Fn(&Vector<3>) -> f64 + Sync,
    lo: Vector<3>,
    hi: Vector<3>,
    spacing: f64,
) -> Vec<Triangle> {
    let n: [usize; 3] = std::array::from_fn(|k| (((hi[k] - lo[k]) / spacing).ceil() as usize).max(1) + 1);
    let id = |i: usize, j: usize, k: usize| i + n[0] * (j + n[1] * k);
    let point = |c: usize| {
        let (i, j, k) = (c % n[0], (c / n[0]) % n[1], c / (n[0] * n[1]));
        lo + Vector::<3>::new(i as f64, j as f64, k as f64) * spacing
    };
    let values: Vec<f64> = (0..n[0] * n[1] * n[2]).map(|c| f(&point(c))).collect();
    // The crossing on an edge by bisection of f itself, not by interpolating its corner
    // values: f is often a min/max of distances (a union of tubes cut by caps), and linear
    // interpolation across its kinks leaves ledges along sharp rims. Always from the lower
    // corner id, so that the two cells sharing an edge find bit-identical crossings.
    let cross = |a: usize, b: usize| {
        let (a, b) = if a < b { (a, b) } else { (b, a) };
        let (pa, pb) = (point(a), point(b));
        let (mut lo_t, mut hi_t) = (0.0, 1.0);
        let inside_a = values[a] < 0.0;
        for _ in 0..48 {
            let mid = 0.5 * (lo_t + hi_t);
            if (f(&(pa + (pb - pa) * mid)) < 0.0) == inside_a {
                lo_t = mid;
            } else {
                hi_t = mid;
            }
        }
        pa + (pb - pa) * (0.5 * (lo_t + hi_t))
    };
    // Six tetrahedra: corner 0 to corner 7 through every order of the three axes.
    const ORDERS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    let mut out = Vec::new();
    for k in 0..n[2] - 1 {
        for j in 0..n[1] - 1 {
            for i in 0..n[0] - 1 {
                for order in ORDERS {
                    let mut c = [i, j, k];
                    let mut tet = [id(c[0], c[1], c[2]); 4];
                    for (s, &axis) in order.iter().enumerate() {
                        c[axis] += 1;
                        tet[s + 1] = id(c[0], c[1], c[2]);
                    }
                    let (inside, outside): (Vec<usize>, Vec<usize>) = tet.iter().partition(|&&v| values[v] < 0.0);
                    let tris: Vec<Triangle> = match inside.len() {
                        1 => vec![[
                            cross(inside[0], outside[0]),
                            cross(inside[0], outside[1]),
                            cross(inside[0], outside[2]),
                        ]],
                        3 => vec![[
                            cross(outside[0], inside[0]),
                            cross(outside[0], inside[1]),
                            cross(outside[0], inside[2]),
                        ]],
                        2 => {
                            let (a, b, c2, d) = (inside[0], inside[1], outside[0], outside[1]);
                            let q = [cross(a, c2), cross(a, d), cross(b, d), cross(b, c2)];
                            vec![[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
                        }
                        _ => continue,
                    };
                    let centroid = |vs: &[usize]| vs.iter().map(|&v| point(v)).sum::<Vector<3>>() / vs.len() as f64;
                    let outward = centroid(&outside) - centroid(&inside);
                    for t in tris {
                        let normal = (t[1] - t[0]).cross(&(t[2] - t[0]));
                        out.push(if normal.dot(&outward) < 0.0 { [t[0], t[2], t[1]] } else { t });
                    }
                }
            }
        }
    }
    out
}

/// The point of triangle `t` closest to `x` (Ericson, Real-Time Collision Detection, 5.1.5).
pub fn closest_point(x: &Vector<3>, t: &Triangle) -> Vector<3> {
    let [a, b, c] = *t;
    let (ab, ac, ap) = (b - a, c - a, x - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = x - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = x - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Parses STL bytes (ASCII or binary) into `(patch name, triangles)` pairs. `source` names the
/// input in errors; `default_name` names a binary file's single patch and unnamed ASCII solids.
pub fn parse_stl(bytes: &[u8], source: &str, default_name: &str) -> Result<Vec<(String, Vec<Triangle>)>> {
    // A binary file may also begin with "solid": its size, fixed by the count in its header,
    // tells the two apart.
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() == 84 + 50 * n {
            let f = |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64;
            let tris = (0..n)
                .map(|t| {
                    let o = 84 + 50 * t + 12;
                    std::array::from_fn(|v| Vector::<3>::new(f(o + 12 * v), f(o + 12 * v + 4), f(o + 12 * v + 8)))
                })
                .collect();
            return Ok(vec![(default_name.to_string(), tris)]);
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| {
        input_error(source, "neither a binary STL (size does not match its triangle count) nor ASCII text")
    })?;
    let mut out: Vec<(String, Vec<Triangle>)> = Vec::new();
    let mut solid: Option<(String, Vec<Triangle>)> = None;
    let mut corners: Vec<Vector<3>> = Vec::new();
    for (line_no, line) in text.lines().enumerate() {
        let at = |reason: String| input_error(source, format!("line {}: {reason}", line_no + 1));
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else { continue };
        match key {
            "solid" => {
                if solid.is_some() {
                    return Err(at("`solid` inside another solid".into()));
                }
                let name: Vec<&str> = words.collect();
                let name = if name.is_empty() { default_name.to_string() } else { name.join(" ") };
                solid = Some((name, Vec::new()));
            }
            "endsolid" => match solid.take() {
                Some(s) => out.push(s),
                None => return Err(at("`endsolid` without `solid`".into())),
            },
            "vertex" => {
                let c: Vec<f64> = words
                    .map(|w| w.parse::<f64>())
                    .collect::<std::result::Result<_, _>>()
                    .map_err(|e| at(format!("bad vertex: {e}")))?;
                if c.len() != 3 {
                    return Err(at(format!("a vertex has 3 coordinates, this one {}", c.len())));
                }
                corners.push(Vector::<3>::new(c[0], c[1], c[2]));
            }
            "endloop" => {
                if corners.len() != 3 {
                    return Err(at(format!("a facet has 3 vertices, this one {}", corners.len())));
                }
                let Some((_, tris)) = solid.as_mut() else {
                    return Err(at("facet outside a solid".into()));
                };
                tris.push([corners[0], corners[1], corners[2]]);
                corners.clear();
            }
            "facet" | "outer" | "endfacet" => {}
            other => return Err(at(format!("unexpected keyword `{other}`"))),
        }
    }
    if let Some((name, _)) = solid {
        return Err(input_error(source, format!("solid `{name}` has no `endsolid`")));
    }
    if out.is_empty() {
        return Err(SphError::Empty(format!("solids in {source}")));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed axis-aligned unit cube, its face x = 1 a separate patch "cap".
    fn cube() -> TriMesh {
        let v = |x: f64, y: f64, z: f64| Vector::<3>::new(x, y, z);
        let quad = |a, b, c, d| vec![[a, b, c], [a, c, d]];
        let mut wall = Vec::new();
        wall.extend(quad(v(0., 0., 0.), v(0., 1., 0.), v(0., 1., 1.), v(0., 0., 1.)));
        wall.extend(quad(v(0., 0., 0.), v(1., 0., 0.), v(1., 0., 1.), v(0., 0., 1.)));
        wall.extend(quad(v(0., 1., 0.), v(1., 1., 0.), v(1., 1., 1.), v(0., 1., 1.)));
        wall.extend(quad(v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)));
        wall.extend(quad(v(0., 0., 1.), v(1., 0., 1.), v(1., 1., 1.), v(0., 1., 1.)));
        let cap = quad(v(1., 0., 0.), v(1., 1., 0.), v(1., 1., 1.), v(1., 0., 1.));
        TriMesh::new(vec![("wall".into(), wall), ("cap".into(), cap)]).unwrap()
    }

    #[test]
    fn inside_outside_and_distance() {
        let m = cube();
        assert!(m.contains(&Vector::<3>::new(0.5, 0.5, 0.5)));
        assert!(m.contains(&Vector::<3>::new(0.05, 0.5, 0.5)));
        assert!(!m.contains(&Vector::<3>::new(1.05, 0.5, 0.5)));
        assert!(!m.contains(&Vector::<3>::new(-0.05, 0.5, 0.5)));
        // Points on the lattice of the cube's own edges (the ray would graze edges).
        assert!(m.contains(&Vector::<3>::new(0.25, 0.5, 0.5)));
        let x = Vector::<3>::new(0.9, 0.5, 0.5);
        let (d, t) = m.nearest(&x, 0.5, |_| true).unwrap();
        assert!((d - 0.1).abs() < 1e-12 && m.patch_of(t) == 1);
        let (d, _) = m.nearest(&x, 0.5, |p| p == 0).unwrap();
        assert!((d - 0.5).abs() < 1e-12);
        assert!(m.nearest(&x, 0.05, |_| true).is_none());
    }

    #[test]
    fn disc_points_outward() {
        let m = cube();
        let d = m.disc(1).unwrap();
        assert!((d.centre - Vector::<3>::new(1.0, 0.5, 0.5)).norm() < 1e-12);
        assert!((d.normal - Vector::<3>::x()).norm() < 1e-12);
        assert!((d.area - 1.0).abs() < 1e-12 && (d.radius - 0.5f64.sqrt()).abs() < 1e-12);
        // The wall is not flat.
        assert!(matches!(m.disc(0), Err(SphError::Input { .. })));
    }

    #[test]
    fn stl_round_trip_ascii_and_binary() {
        let m = cube();
        let dir = std::env::temp_dir().join(format!("sphkit-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("cube.stl");
        m.write_stl(&path).unwrap();
        let back = TriMesh::read_stl(&path).unwrap();
        assert_eq!(back.patches(), m.patches());
        assert_eq!(back.triangles().len(), m.triangles().len());
        // Binary: 80-byte header, count, then normal + 3 corners + attribute per triangle.
        let mut bin = vec![0u8; 80];
        bin[..5].copy_from_slice(b"solid");
        bin.extend((m.triangles().len() as u32).to_le_bytes());
        for t in m.triangles() {
            bin.extend([0u8; 12]);
            for v in t {
                for c in v.iter() {
                    bin.extend((*c as f32).to_le_bytes());
                }
            }
            bin.extend([0u8; 2]);
        }
        let parsed = parse_stl(&bin, "cube.bin", "vessel").unwrap();
        assert_eq!(parsed.len(), 1);
        assert_eq!(parsed[0].0, "vessel");
        assert_eq!(parsed[0].1.len(), 12);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn implicit_sphere_is_closed_and_round() {
        let r = 1.0;
        let tris = triangulate_implicit(|x| x.norm() - r, Vector::<3>::repeat(-1.5), Vector::<3>::repeat(1.5), 0.1);
        let m = TriMesh::new(vec![("sphere".into(), tris)]).unwrap();
        // Enclosed volume by the divergence theorem, and every corner on the sphere.
        let volume: f64 = m.triangles().iter().map(|t| t[0].dot(&t[1].cross(&t[2])) / 6.0).sum();
        let exact = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        assert!((volume - exact).abs() < 0.01 * exact, "volume {volume} vs {exact}");
        let worst = m.triangles().iter().flatten().map(|v| (v.norm() - r).abs()).fold(0.0, f64::max);
        assert!(worst < 0.01, "corner off the sphere by {worst}");
        // Inside/outside agrees with the implicit function away from the surface.
        for k in 0..200 {
            let x = Vector::<3>::new((k as f64 * 0.37).sin(), (k as f64 * 0.73).cos(), (k as f64 * 0.11).sin()) * 1.3;
            if (x.norm() - r).abs() > 0.05 {
                assert_eq!(m.contains(&x), x.norm() < r, "at {x:?}");
            }
        }
    }

    #[test]
    fn bad_stl_is_a_typed_error_naming_the_line() {
        let text = "solid wall\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 nan?\n";
        match parse_stl(text.as_bytes(), "bad.stl", "x") {
            Err(SphError::Input { input, reason }) => {
                assert_eq!(input, "bad.stl");
                assert!(reason.contains("line 5"), "{reason}");
            }
            other => panic!("expected an input error, got {other:?}"),
        }
        assert!(parse_stl(b"solid a\nendsolid a\nsolid b\n", "open.stl", "x").is_err());
        assert!(matches!(TriMesh::new(vec![]), Err(SphError::Empty(_))));
        let nan = Vector::<3>::new(f64::NAN, 0.0, 0.0);
        assert!(matches!(TriMesh::new(vec![("w".into(), vec![[nan, nan, nan]])]), Err(SphError::Input { .. })));
    }
}
