//! Fields on a surface mesh (`sphkit_geometry::mesh`): scattered values (wall shear sites)
//! averaged onto the corners and faces of a triangulated surface, and the `.vtp` file
//! (`sphkit::output::write_surface_vtp`) that carries them to ParaView.

use sphkit::output::write_surface_vtp;
use sphkit::{SphError, Vector};
use sphkit_geometry::mesh::{scattered_average, triangulate_implicit, TriMesh};
use vtkio::model::{Attribute, DataSet, Piece, VertexNumbers};
use vtkio::Vtk;

/// A unit sphere triangulated at `spacing`, one patch.
fn sphere(spacing: f64) -> TriMesh {
    let tris = triangulate_implicit(|x| x.norm() - 1.0, Vector::<3>::repeat(-1.3), Vector::<3>::repeat(1.3), spacing);
    TriMesh::new(vec![("wall".to_string(), tris)]).unwrap()
}

/// `n` points spread evenly over the unit sphere (a Fibonacci lattice).
fn sphere_points(n: usize) -> Vec<Vector<3>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            Vector::<3>::new(r * (golden * k as f64).cos(), r * (golden * k as f64).sin(), z)
        })
        .collect()
}

#[test]
fn site_values_averaged_onto_the_surface_and_written_as_vtp() {
    let mesh = sphere(0.1);
    let surface = mesh.indexed(|_| true);
    assert_eq!(surface.faces.len(), mesh.triangles().len());
    // A closed surface of triangles: each corner is shared (V − E + F = 2, E = 3F/2).
    assert_eq!(surface.vertices.len() as i64 - surface.faces.len() as i64 / 2, 2, "corners are not shared");
    // Sites about 0.1 apart carry f = z, none above z = 0.6.
    let sites = sphere_points(1200);
    let values: Vec<Option<f64>> = sites.iter().map(|x| (x[2] <= 0.6).then_some(x[2])).collect();
    let reach = 0.2;
    let at = scattered_average(&surface.vertices, &sites, &values, reach).unwrap();
    let (mut worst, mut inner): (f64, f64) = (0.0, 0.0);
    for (x, v) in surface.vertices.iter().zip(&at) {
        let near = sites.iter().zip(&values).any(|(s, f)| f.is_some() && (s - x).norm() < reach);
        assert_eq!(v.is_nan(), !near, "at {x:?}: {v}, a site with a value within reach: {near}");
        if !v.is_nan() {
            worst = worst.max((v - x[2]).abs());
            if x[2] < 0.6 - reach {
                inner = inner.max((v - x[2]).abs());
            }
        }
    }
    // A weighted mean of f = z over the sites within reach is within the reach of f at the
    // corner. Where the sites surround the corner the first-order error cancels and what is
    // left is of the order of the sphere's curvature times the reach squared, a few 1e-3
    // (the corners sit on the sphere within the triangulation's error, as the sites do).
    eprintln!("worst |f − z| at the corners: {worst:.4}, at corners surrounded by sites {inner:.4} (reach {reach})");
    assert!(worst < reach, "{worst}");
    assert!(inner < 0.1 * reach, "{inner}");

    let dir = std::env::temp_dir().join(format!("sphkit-surface-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("surface.vtp");
    let faces = scattered_average(&surface.centroids(), &sites, &values, reach).unwrap();
    surface.write_vtp(&path, &[("f", at.clone())], &[("f_face", faces.clone())]).unwrap();
    let vtk = Vtk::import(&path).unwrap();
    let DataSet::PolyData { pieces, .. } = vtk.data else { panic!("not poly data") };
    let Piece::Inline(piece) = &pieces[0] else { panic!("piece not inline") };
    assert_eq!(piece.num_points(), surface.vertices.len());
    let Some(VertexNumbers::XML { connectivity, offsets }) = &piece.polys else { panic!("no polygons") };
    assert_eq!(offsets.len(), surface.faces.len());
    assert_eq!(connectivity[..3], surface.faces[0].map(u64::from));
    let field = |data: &[Attribute], name: &str| -> Vec<f64> {
        data.iter()
            .find_map(|a| match a {
                Attribute::DataArray(d) if d.name == name => Some(d.data.clone().cast_into::<f64>().unwrap()),
                _ => None,
            })
            .unwrap_or_else(|| panic!("no field {name}"))
    };
    let same =
        |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()));
    assert!(same(&field(&piece.data.point, "f"), &at), "vertex values changed on the way through the file");
    assert!(same(&field(&piece.data.cell, "f_face"), &faces), "face values changed on the way through the file");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_surface_fields_are_refused_by_name() {
    let path = std::env::temp_dir().join("sphkit-never-written.vtp");
    let v = [Vector::<3>::zeros(), Vector::<3>::x(), Vector::<3>::y()];
    let err = write_surface_vtp(&path, &v, &[[0, 1, 2]], &[("tawss", vec![1.0, 2.0])], &[]).unwrap_err();
    assert!(matches!(&err, SphError::Output(m) if m.contains("tawss") && m.contains("3 vertices")), "{err}");
    let err = write_surface_vtp(&path, &v, &[[0, 1, 3]], &[], &[]).unwrap_err();
    assert!(matches!(&err, SphError::Output(m) if m.contains("triangle 0") && m.contains("vertex 3")), "{err}");
    let err = write_surface_vtp(&path, &v, &[[0, 1, 2]], &[], &[("osi", vec![])]).unwrap_err();
    assert!(matches!(&err, SphError::Output(m) if m.contains("osi") && m.contains("1 triangles")), "{err}");
    assert!(!path.exists());
    let sites = [Vector::<3>::zeros()];
    assert!(scattered_average(&v, &sites, &[Some(1.0), None], 0.5).is_err(), "values of other sources");
    assert!(scattered_average(&v, &sites, &[Some(1.0)], f64::NAN).is_err());
    assert!(scattered_average(&v, &sites, &[Some(1.0)], 0.0).is_err());
    assert_eq!(scattered_average(&v[..1], &sites, &[Some(1.0)], 0.5).unwrap(), vec![1.0]);
}
