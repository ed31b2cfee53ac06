//! The §5.2 step-through explorer's data: pinned, written by the example, and true to the
//! printed recursion trees.

use crate::common::{self, pin_json};

use uas::plot::explorer::bspline_replay;
use uas::trajectory::bspline::{BSplineFile, basis};

fn replay() -> Vec<uas::plot::explorer::BSplineCase> {
    let (_, example, illustration) = BSplineFile::load(uas::cli::bundled_data("bspline.toml")).unwrap();
    bspline_replay(&example, &illustration)
}

#[test]
fn bspline_explorer_is_pinned() {
    pin_json!("bspline_explorer", replay());
}

#[test]
fn the_example_writes_the_pinned_explorer_data() {
    let dir = common::scratch_dir("json_bspline_explorer");
    let out = common::run_example("bspline", &["--figures", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("bspline_explorer.json")).unwrap()).unwrap();
    let pinned: serde_json::Value =
        serde_json::from_str(&common::snapshot_body("bspline_explorer.json")).unwrap();
    assert_eq!(written, pinned);
}

/// The report's case steps through exactly the tree rows the answer prints, and every sampled
/// function is the library's basis function.
#[test]
fn explorer_rows_are_the_printed_tree() {
    let cases = replay();
    let printed = common::snapshot_body("bspline");
    let tree: Vec<&str> = printed
        .lines()
        .skip_while(|l| !l.starts_with("Cox–de Boor"))
        .skip(1)
        .take_while(|l| !l.is_empty())
        .collect();
    let rows: Vec<&str> = cases[0].rows.iter().map(|r| r.row.text.as_str()).collect();
    assert_eq!(rows, tree);
    for case in &cases {
        for row in &case.rows {
            let values = &case.functions[&row.key];
            for (x, v) in case.u.iter().zip(values) {
                assert_eq!(*v, basis(&case.knots, row.row.index, row.row.order - 1, *x), "{}", row.caption);
            }
        }
    }
}
