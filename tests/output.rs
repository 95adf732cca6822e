//! VTK output: the frames ParaView opens carry the particle data, and the `.pvd` series lists them.

use sphkit::output::VtkSeries;
use sphkit::{LifeStatus, ParticleInit, Particles, Vector};
use vtkio::model::{Attribute, DataSet, Piece};
use vtkio::Vtk;

#[test]
fn frames_and_series_round_trip() {
    let dir = std::env::temp_dir().join(format!("sphkit-output-test-{}", std::process::id()));
    let mut p = Particles::<2>::from_inits((0..5).map(|k| {
        ParticleInit::new(Vector::<2>::new(k as f64, 0.5), 1.0, 1000.0 + k as f64, 0.1)
            .with_velocity(Vector::<2>::new(0.0, k as f64))
    }))
    .unwrap();
    p.status_mut()[2] = LifeStatus::Dying;
    p.delete(4).unwrap();
    let mut series = VtkSeries::new(&dir, "test").unwrap();
    let f0 = series.write(&p, 0.0).unwrap();
    series.write(&p, 0.5).unwrap();
    let pvd = std::fs::read_to_string(series.pvd_path()).unwrap();
    assert!(
        pvd.contains("test_00000.vtu") && pvd.contains("test_00001.vtu") && pvd.contains("timestep=\"5e-1\""),
        "{pvd}"
    );

    let vtk = Vtk::import(&f0).unwrap();
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else { panic!("not an unstructured grid") };
    let Piece::Inline(piece) = &pieces[0] else { panic!("piece not inline") };
    assert_eq!(piece.num_points(), 4, "deleted particles are not written");
    let find = |name: &str| {
        piece.data.point.iter().find_map(|a| match a {
            Attribute::DataArray(d) if d.name == name => Some(d.data.clone()),
            _ => None,
        })
    };
    let status: Vec<i32> = find("status").unwrap().cast_into().unwrap();
    assert_eq!(status, vec![1, 1, 2, 1]);
    let rho: Vec<f64> = find("density").unwrap().cast_into().unwrap();
    assert_eq!(rho, vec![1000.0, 1001.0, 1002.0, 1003.0]);
    let vel: Vec<f64> = find("velocity").unwrap().cast_into().unwrap();
    assert_eq!(vel.len(), 12, "vectors padded to 3 components");
    assert_eq!(vel[3 * 3 + 1], 3.0);
    for name in ["pressure", "id", "mass", "h", "material", "group"] {
        assert!(find(name).is_some(), "missing field {name}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn frames_in<const D: usize>() {
    let dir = std::env::temp_dir().join(format!("sphkit-output-test-{D}d-{}", std::process::id()));
    let p = Particles::<D>::from_inits((0..3).map(|k| ParticleInit::new(Vector::<D>::repeat(k as f64), 1.0, 1.0, 0.1)))
        .unwrap();
    let mut series = VtkSeries::new(&dir, "d").unwrap();
    let f = series.write(&p, 0.0).unwrap();
    let vtk = Vtk::import(&f).unwrap();
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else { panic!("not an unstructured grid") };
    let Piece::Inline(piece) = &pieces[0] else { panic!("piece not inline") };
    let pts: Vec<f64> = piece.points.clone().cast_into().unwrap();
    assert_eq!(pts.len(), 9, "D={D}: points padded to 3 components");
    assert_eq!(pts[3..6].iter().filter(|&&x| x == 1.0).count(), D, "D={D}: {pts:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn frames_in_1d_and_3d() {
    frames_in::<1>();
    frames_in::<3>();
}

#[test]
fn a_csv_file_has_its_header_and_rows_and_refuses_a_short_row() {
    let dir = std::env::temp_dir().join(format!("sphkit-csv-{}", std::process::id()));
    let mut csv = sphkit::output::Csv::create(dir.join("nested/probe.csv"), &["t", "u"]).unwrap();
    csv.row(&[0.5, 1.25]).unwrap();
    let err = csv.row(&[1.0]).unwrap_err();
    assert!(
        matches!(err, sphkit::SphError::Output(ref m) if m.contains("probe.csv") && m.contains("2 columns")),
        "{err}"
    );
    let path = csv.finish().unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "t,u\n0.5,1.25\n");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn points_with_fields_round_trip_and_a_short_field_is_refused() {
    let dir = std::env::temp_dir().join(format!("sphkit-output-points-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("sites.vtu");
    let pts: Vec<Vector<2>> = (0..3).map(|k| Vector::<2>::new(k as f64, 1.0)).collect();
    let wss: Vec<Vector<2>> = (0..3).map(|k| Vector::<2>::new(0.5 * k as f64, 0.0)).collect();
    sphkit::output::write_points_vtu(&path, &pts, &[("tawss", vec![0.1, f64::NAN, 0.3])], &[("wss", wss.clone())])
        .unwrap();
    let vtk = Vtk::import(&path).unwrap();
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else { panic!("not an unstructured grid") };
    let Piece::Inline(piece) = &pieces[0] else { panic!("piece not inline") };
    assert_eq!(piece.num_points(), 3);
    let find = |name: &str| {
        piece.data.point.iter().find_map(|a| match a {
            Attribute::DataArray(d) if d.name == name => Some(d.data.clone()),
            _ => None,
        })
    };
    let tawss: Vec<f64> = find("tawss").unwrap().cast_into().unwrap();
    assert_eq!((tawss[0], tawss[2]), (0.1, 0.3));
    assert!(tawss[1].is_nan(), "a missing value is NaN");
    let v: Vec<f64> = find("wss").unwrap().cast_into().unwrap();
    assert_eq!(v, vec![0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0]);
    let e = sphkit::output::write_points_vtu(&path, &pts, &[("osi", vec![0.0; 2])], &[]).unwrap_err();
    assert!(e.to_string().contains("osi") && e.to_string().contains("2 values for 3 points"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}
