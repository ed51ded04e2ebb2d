//! Unit tests of `hand::urdf_check` (a file of their own to keep `urdf_check.rs` short).

use super::*;

#[test]
fn eigenvalues_of_symmetric_matrices() {
    let e = symmetric_eigenvalues([[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]]);
    assert_eq!(e, [1.0, 2.0, 3.0]);
    // [[2,1,0],[1,2,0],[0,0,5]] has eigenvalues 1, 3, 5.
    let e = symmetric_eigenvalues([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 5.0]]);
    for (a, b) in e.iter().zip([1.0, 3.0, 5.0]) {
        assert!((a - b).abs() < 1e-12, "{e:?}");
    }
}

#[test]
fn scan_limits_depth_roots_and_doctype() {
    let deep = format!("<robot>{}{}</robot>", "<a>".repeat(40), "</a>".repeat(40));
    assert!(scan_xml(&deep, "d.urdf").unwrap_err().to_string().contains("nested deeper"));
    let two = "<robot name=\"a\"/><robot name=\"b\"/>";
    assert!(scan_xml(two, "t.urdf").unwrap_err().to_string().contains("second root"));
    let dt = "<!DOCTYPE robot [<!ENTITY a \"b\">]><robot/>";
    assert!(scan_xml(dt, "x.urdf").unwrap_err().to_string().contains("DOCTYPE"));
    assert!(scan_xml("<robot><link name=\"a\"/></robot>", "ok.urdf").is_ok());
    let unclosed = "<robot><link>";
    assert!(scan_xml(unclosed, "u.urdf").is_err());
}
