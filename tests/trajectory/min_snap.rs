//! Minimum snap (§6.4, §7.3): pinned answers, an independent solve of the equality-only case,
//! the constraints re-checked on the solution, random problems for the CasADi check, bad input.

use crate::common::{self, pin_json, pin_text};

use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use uas::trajectory::min_snap::falling;
use uas::trajectory::{
    Corridor, MinSnapError, MinSnapFile, MinSnapProblem, Waypoint, degree_study, min_snap, min_snap_report,
};

fn bundled(name: &str) -> MinSnapFile {
    MinSnapFile::load(uas::cli::bundled_data(name)).expect("bundled data")
}

#[test]
fn min_snap_answer_is_pinned() {
    let report = min_snap_report(&bundled("min_snap.toml")).unwrap();
    pin_text!("min_snap", report.to_string());
    pin_json!("min_snap", report);
}

#[test]
fn hoops_study_is_pinned() {
    // What `cargo run --example min_snap_hoops` prints: the file's 20 and 7..=20, sorted.
    let study = degree_study(&bundled("min_snap_hoops.toml"), &(7..=20).collect::<Vec<_>>());
    pin_text!("min_snap_hoops", study.to_string());
}

/// §6.4: every constraint holds on the solved coefficients, and the cost is what the
/// coefficients give.
#[test]
fn maze_solution_meets_every_constraint() {
    let file = bundled("min_snap.toml");
    let p = &file.problem;
    let (t, _) = min_snap(p).unwrap();
    for c in &p.corridors {
        let x = t.point(0, c.time);
        for a in 0..3 {
            assert!(x[a] >= c.lower[a] - 1e-7 && x[a] <= c.upper[a] + 1e-7, "corridor at {}: {x:?}", c.time);
        }
    }
    for w in &p.waypoints {
        for (d, v) in w.fixed.iter().enumerate() {
            if let Some(v) = v {
                let x = t.point(d, w.time);
                for a in 0..3 {
                    assert!((x[a] - v[a]).abs() < 1e-7, "waypoint at {} derivative {d}", w.time);
                }
            }
        }
    }
    for s in 1..p.knots.len() - 1 {
        let k = p.knots[s];
        for d in 0..=p.continuity {
            for a in 0..3 {
                let left = t.eval(a, d, k - 1e-9);
                let right = t.eval(a, d, k);
                assert!((left - right).abs() < 1e-4 * (1.0 + right.abs()), "knot {s} derivative {d}");
            }
        }
    }
    // z is pinned at 1 m at rest and its box allows it: the cheapest z is constant.
    assert!((0..300).all(|i| (t.eval(2, 0, 2.99 * i as f64 / 299.0) - 1.0).abs() < 1e-6));
    assert!(t.cost(4) > 0.0);
}

/// Without corridors the QP is a linear KKT system: solve it directly (nalgebra, raw time, no
/// solver) and compare with clarabel's answer through min_snap.
#[test]
fn equality_only_problem_matches_a_direct_kkt_solve() {
    let rest =
        |t: f64, p: Option<[f64; 3]>| Waypoint { time: t, fixed: vec![p, Some([0.0; 3]), Some([0.0; 3])] };
    let p = MinSnapProblem {
        degree: 7,
        minimise: 4,
        continuity: 6,
        knots: vec![0.0, 1.0, 2.5, 3.0],
        waypoints: vec![
            rest(0.0, Some([0.0, 0.0, 1.0])),
            Waypoint { time: 1.0, fixed: vec![Some([1.0, 2.0, 1.5])] },
            Waypoint { time: 2.5, fixed: vec![Some([3.0, 1.0, 1.0])] },
            rest(3.0, Some([4.0, 0.0, 1.0])),
        ],
        corridors: vec![],
    };
    let (t, _) = min_snap(&p).unwrap();
    let (n, m) = (8, 3);
    for axis in 0..3 {
        // Unknowns a_{s,i} of x = Σ a_i (t − t_s)^i; cost ∫ (x'''')² dt per segment.
        let size = n * m;
        let mut h = DMatrix::zeros(size, size);
        for s in 0..m {
            let len = p.knots[s + 1] - p.knots[s];
            for i in 4..n {
                for j in 4..n {
                    let e = (i + j - 7) as i32;
                    h[(s * n + i, s * n + j)] = falling(i, 4) * falling(j, 4) * len.powi(e) / e as f64;
                }
            }
        }
        let row = |_segment: usize, d: usize, tau: f64| -> Vec<f64> {
            (0..n).map(|i| if i < d { 0.0 } else { falling(i, d) * tau.powi((i - d) as i32) }).collect()
        };
        let mut rows: Vec<(Vec<f64>, f64)> = Vec::new();
        let mut put = |entries: Vec<(usize, f64)>, rhs: f64| {
            let mut r = vec![0.0; size];
            for (j, v) in entries {
                r[j] += v;
            }
            rows.push((r, rhs));
        };
        for w in &p.waypoints {
            let knot = p.knots.iter().position(|k| *k == w.time).unwrap();
            let (s, local) = if knot == m { (m - 1, p.knots[m] - p.knots[m - 1]) } else { (knot, 0.0) };
            for (d, v) in w.fixed.iter().enumerate() {
                if let Some(v) = v {
                    put(
                        row(s, d, local).into_iter().enumerate().map(|(i, c)| (s * n + i, c)).collect(),
                        v[axis],
                    );
                }
            }
        }
        for s in 1..m {
            let len = p.knots[s] - p.knots[s - 1];
            for d in 0..=p.continuity {
                let mut e: Vec<(usize, f64)> =
                    row(s - 1, d, len).into_iter().enumerate().map(|(i, c)| ((s - 1) * n + i, c)).collect();
                e.extend(row(s, d, 0.0).into_iter().enumerate().map(|(i, c)| (s * n + i, -c)));
                put(e, 0.0);
            }
        }
        let k = rows.len();
        let mut kkt = DMatrix::zeros(size + k, size + k);
        let mut rhs = DVector::zeros(size + k);
        kkt.view_mut((0, 0), (size, size)).copy_from(&(2.0 * &h));
        for (r, (entries, b)) in rows.iter().enumerate() {
            for j in 0..size {
                kkt[(size + r, j)] = entries[j];
                kkt[(j, size + r)] = entries[j];
            }
            rhs[size + r] = *b;
        }
        let a = kkt.lu().solve(&rhs).expect("KKT system is regular");
        for s in 0..m {
            let len = p.knots[s + 1] - p.knots[s];
            for i in 0..n {
                let ours = t.coefficients[s][axis][i] / len.powi(i as i32);
                assert!(
                    (ours - a[s * n + i]).abs() < 1e-5 * (1.0 + a[s * n + i].abs()),
                    "axis {axis} s {s} a{i}: {ours} vs {}",
                    a[s * n + i]
                );
            }
        }
    }
}

/// A small deterministic generator, so the random problems are the same on every run.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

#[derive(Serialize)]
struct RandomCase {
    problem: MinSnapProblem,
    coefficients: Vec<[Vec<f64>; 3]>,
    cost: f64,
}

/// Random feasible problems: rest to rest, corridors around a straight-line guess at interior
/// times. Pinned as JSON for the CasADi check, which rebuilds and solves each one itself.
#[test]
fn random_problems_are_pinned() {
    let mut rng = Lcg(2024);
    let mut cases = Vec::new();
    for _ in 0..4 {
        let m = 2 + (rng.next() * 3.0) as usize;
        let mut knots = vec![0.0];
        for _ in 0..m {
            let last = *knots.last().unwrap();
            knots.push(last + rng.range(0.8, 2.0));
        }
        let end_time = knots[m];
        let start = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(0.5, 1.5)];
        let goal = [rng.range(3.0, 6.0), rng.range(-3.0, 3.0), rng.range(0.5, 1.5)];
        let rest =
            |t: f64, p: [f64; 3]| Waypoint { time: t, fixed: vec![Some(p), Some([0.0; 3]), Some([0.0; 3])] };
        let mut corridors = Vec::new();
        for s in 0..m {
            let t = rng.range(knots[s] + 0.2, knots[s + 1] - 0.2);
            let f = t / end_time;
            let guess: Vec<f64> =
                (0..3).map(|a| start[a] + f * (goal[a] - start[a]) + rng.range(-0.5, 0.5)).collect();
            let half = rng.range(0.05, 0.4);
            corridors.push(Corridor {
                time: t,
                lower: [0, 1, 2].map(|a| guess[a] - half),
                upper: [0, 1, 2].map(|a| guess[a] + half),
            });
        }
        let problem = MinSnapProblem {
            degree: 7,
            minimise: 4,
            continuity: 4,
            knots,
            waypoints: vec![rest(0.0, start), rest(end_time, goal)],
            corridors,
        };
        let (t, _) = min_snap(&problem).expect("generated problems are feasible");
        cases.push(RandomCase { cost: t.cost(4), coefficients: t.coefficients, problem });
    }
    pin_json!("min_snap_random", cases);
}

#[test]
fn infeasible_corridor_is_named() {
    let mut p = bundled("min_snap.toml").problem;
    // Corridor 1 at t = 0 moved off the fixed start (0, 0, 1).
    p.corridors[0].lower[0] = 0.2;
    assert_eq!(min_snap(&p).unwrap_err(), MinSnapError::InfeasibleCorridor { corridor: 1, time: 0.0 });
}

fn bad(file_name: &str, from: &str, to: &str, expect: &[&str]) {
    let good = std::fs::read_to_string(uas::cli::bundled_data("min_snap.toml")).unwrap();
    assert!(good.contains(from), "{from}");
    common::assert_bad_input("min_snap", file_name, &good.replacen(from, to, 1), expect);
}

fn line_of(prefix: &str) -> usize {
    let good = std::fs::read_to_string(uas::cli::bundled_data("min_snap.toml")).unwrap();
    good.lines().position(|l| l.starts_with(prefix)).unwrap() + 1
}

#[test]
fn min_snap_rejects_bad_data() {
    let l = line_of("x_lower");
    bad(
        "empty.toml",
        "7.65, 8.6]",
        "7.9, 8.6]",
        &[&format!("empty.toml:{l}: field `corridors.x_lower`"), "corridor 3", "empty box"],
    );
    let l = line_of("times");
    bad(
        "order.toml",
        "times   = [0.0, 1.15, 1.84",
        "times   = [0.0, 1.84, 1.15",
        &[&format!("order.toml:{l}: field `corridors.times`"), "corridor 3", "must increase"],
    );
    bad(
        "late.toml",
        "1.84, 2.99]   # s",
        "1.84, 3.5]   # s",
        &[&format!("late.toml:{l}: field `corridors.times`"), "corridor 4", "outside"],
    );
    bad(
        "infeasible.toml",
        "x_lower = [-0.5,",
        "x_lower = [0.2,",
        &[&format!("infeasible.toml:{l}: field `corridors.times`"), "corridor 1 (t = 0 s) cannot be met"],
    );
    let l = line_of("knots");
    bad(
        "knots.toml",
        "knots = [0.0, 1.15, 1.84, 2.99]",
        "knots = [0.0, 1.84, 1.15, 2.99]",
        &[&format!("knots.toml:{l}: field `knots`"), "increasing"],
    );
    let l = line_of("y_upper");
    bad(
        "short.toml",
        "y_upper = [0.5, -0.48, 0.9, 7.25]",
        "y_upper = [0.5, -0.48, 0.9]",
        &[&format!("short.toml:{l}: field `corridors.y_upper`"), "expected 4 values"],
    );
    bad("waypoint.toml", "time = 2.99", "time = 2.5", &["field `waypoint[1].time`", "not one of the knots"]);
    bad("degree.toml", "degree = 7 ", "degree = 3 ", &["field `degree`", "need degree"]);
    // Issue 30, class 5: minimise = 0 reached the solver, whose failure blamed `degree`.
    let l = line_of("minimise");
    bad(
        "minimise.toml",
        "minimise = 4 ",
        "minimise = 0 ",
        &[&format!("minimise.toml:{l}: field `minimise`"), "expected 1 to", "where the origin is", "found 0"],
    );
}

/// The benchmark's 10-segment problem solves and meets its corridors (so the timing is of a
/// real solve, not of an error path).
#[test]
fn benchmark_problem_solves() {
    let file = MinSnapFile::load(uas::cli::project_root().join("benches").join("min_snap_ten.toml")).unwrap();
    let report = min_snap_report(&file).unwrap();
    assert_eq!(report.info.status, "Solved");
    assert_eq!(report.trajectory.coefficients.len(), 10);
    assert!(report.visits.iter().all(|v| v.violation < 1e-7));
}

/// Issue 30, class 1: a degree to compare goes through the data file's bounds. Out of them it is
/// refused by the command line, exit code 2 (it panicked: an index out of bounds at 0, nalgebra on
/// an empty matrix at 3, a capacity overflow at 2^64 − 1); a degree the problem cannot take (below
/// the cost's derivative) is a row that says why, not a crash.
#[test]
fn min_snap_hoops_compare_degrees_are_bounded() {
    let dir = common::scratch_dir("min_snap_hoops_compare");
    for bad in ["0", "31", "18446744073709551615", "-1", "seven"] {
        let flag = format!("--compare={bad}");
        let out = common::run_example("min_snap_hoops", &[&flag, "--figures", dir.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "--compare {bad}: {err}");
        assert!(err.contains(&format!("invalid value '{bad}' for '--compare <DEGREE>'")), "{err}");
        assert!(err.contains("from 1 to 30") && !err.contains("panicked"), "{err}");
        assert!(out.stdout.is_empty());
    }
    let out = common::run_example("min_snap_hoops", &["--compare", "3", "--figures", dir.to_str().unwrap()]);
    let printed = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        printed.contains(
            "degree 3\n  not a degree this problem takes: degree 3 cannot carry continuity up to derivative 4"
        ),
        "{printed}"
    );
    // The library says the same to a caller that skips the command line.
    let file = uas::trajectory::MinSnapFile::load(&uas::cli::bundled_data("min_snap_hoops.toml")).unwrap();
    let study = uas::trajectory::degree_study(&file, &[0, 3, 31]);
    assert!(study.rows.iter().all(|r| r.refused.is_some() && r.solution.is_none()), "{:?}", study.rows);
    assert!(study.rows[2].refused.as_deref().unwrap().contains("more than the 30 this solver takes"));
}

/// Issue 30, class 2: a plan longer than MAX_DURATION is refused when read, naming `knots` and its
/// line (knots ×1e4 took 69 s and 4.75 GB and wrote a 1.4 GB figure: every scan samples each
/// millisecond).
#[test]
fn a_plan_of_hours_is_refused_when_read() {
    let original = std::fs::read_to_string(uas::cli::bundled_data("min_snap_hoops.toml")).unwrap();
    let scale = |line: &str| {
        let (key, rest) = line.split_once('[').unwrap();
        let (items, tail) = rest.split_once(']').unwrap();
        let items: Vec<String> =
            items.split(',').map(|v| format!("{:?}", v.trim().parse::<f64>().unwrap() * 1e4)).collect();
        format!("{key}[{}]{tail}", items.join(", "))
    };
    let text: String = original
        .lines()
        .map(|l| match l.split_once('=') {
            _ if l.starts_with("knots") || l.starts_with("times") => scale(l) + "\n",
            Some((key, value)) if key.trim() == "time" => {
                let v: f64 = value.split('#').next().unwrap().trim().parse().unwrap();
                format!("time = {:?}\n", v * 1e4)
            }
            _ => format!("{l}\n"),
        })
        .collect();
    let dir = common::scratch_dir("min_snap_hours");
    let path = dir.join("hours.toml");
    std::fs::write(&path, &text).unwrap();
    let t0 = std::time::Instant::now();
    let err = uas::trajectory::MinSnapFile::load(&path).unwrap_err().to_string();
    let line = original.lines().position(|l| l.starts_with("knots")).unwrap() + 1;
    assert!(err.contains(&format!("hours.toml:{line}: field `knots`")), "{err}");
    assert!(
        err.contains("expected a plan of at most 600 s from the first knot to the last, found 295000 s"),
        "{err}"
    );
    assert!(t0.elapsed().as_secs() < 5);
}
