//! RRT-Connect on a 2-DOF point robot in a 2-D world with a wall that has a gap.

use popup_planner::rrt::{max_turn_angle, path_length, plan, JointBounds, RrtError, RrtSettings};

/// Axis-aligned rectangle [x0, x1] x [y0, y1].
#[derive(Clone, Copy)]
struct Rect([f64; 4]);

impl Rect {
    fn contains(&self, p: &[f64]) -> bool {
        let [x0, x1, y0, y1] = self.0;
        p[0] >= x0 && p[0] <= x1 && p[1] >= y0 && p[1] <= y1
    }

    /// Exact segment-rectangle intersection (Liang-Barsky clipping).
    fn hits_segment(&self, a: &[f64], b: &[f64]) -> bool {
        let [x0, x1, y0, y1] = self.0;
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (p, q) in [
            (-dx, a[0] - x0),
            (dx, x1 - a[0]),
            (-dy, a[1] - y0),
            (dy, y1 - a[1]),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

/// A wall x in [4.8, 5.2] over y in [0, 10] with a gap y in (7.5, 8.5), or closed.
fn wall(gap: bool) -> Vec<Rect> {
    if gap {
        vec![Rect([4.8, 5.2, 0.0, 7.5]), Rect([4.8, 5.2, 8.5, 10.0])]
    } else {
        vec![Rect([4.8, 5.2, 0.0, 10.0])]
    }
}

fn bounds() -> JointBounds {
    JointBounds {
        lower: vec![0.0, 0.0],
        upper: vec![10.0, 10.0],
    }
}

fn settings(seed: u64) -> RrtSettings {
    RrtSettings {
        max_iterations: 5000,
        step: 0.5,
        seed,
        shortcut_attempts: 200,
        smoothing_passes: 3,
    }
}

const START: [f64; 2] = [1.0, 1.0];
const GOAL: [f64; 2] = [9.0, 1.0];

fn run(seed: u64, gap: bool) -> Result<popup_planner::rrt::RrtPath, RrtError> {
    let obstacles = wall(gap);
    let valid = |q: &[f64]| !obstacles.iter().any(|r| r.contains(q));
    let motion = |a: &[f64], b: &[f64]| !obstacles.iter().any(|r| r.hits_segment(a, b));
    plan(&START, &GOAL, &bounds(), &settings(seed), valid, motion)
}

#[test]
fn finds_a_valid_path_through_the_gap() {
    let path = run(7, true).expect("path");
    let w = &path.waypoints;
    assert_eq!(w[0], START.to_vec());
    assert_eq!(w[w.len() - 1], GOAL.to_vec());
    assert!(path.iterations > 0, "the straight line is blocked");
    let obstacles = wall(true);
    for s in w.windows(2) {
        assert!(
            !obstacles.iter().any(|r| r.hits_segment(&s[0], &s[1])),
            "segment {s:?} hits the wall"
        );
    }
    // the path crosses x = 5 inside the gap
    let crossing = w
        .windows(2)
        .find(|s| (s[0][0] - 5.0) * (s[1][0] - 5.0) <= 0.0)
        .expect("crosses x = 5");
    let t = (5.0 - crossing[0][0]) / (crossing[1][0] - crossing[0][0]);
    let y = crossing[0][1] + t * (crossing[1][1] - crossing[0][1]);
    assert!(y > 7.5 && y < 8.5, "crosses at y = {y}");
    for q in w {
        assert!(q.iter().all(|&x| (0.0..=10.0).contains(&x)));
    }
}

#[test]
fn shortcutting_gets_close_to_the_shortest_path() {
    let path = run(7, true).unwrap();
    // shortest route hugs the lower gap corners (4.8, 7.5) and (5.2, 7.5)
    let d = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let optimal = d(START, [4.8, 7.5]) + 0.4 + d([5.2, 7.5], GOAL);
    assert!(path.shortcut_length <= path.raw_length + 1e-12);
    assert!(
        path.shortcut_length < 1.1 * optimal,
        "shortcut {} vs optimal {optimal}",
        path.shortcut_length
    );
    assert!(path.shortcut_length >= optimal - 1e-9);
    // smoothing cuts corners: never longer than the shortcut path
    let final_length = path_length(&path.waypoints);
    assert!(final_length <= path.shortcut_length + 1e-9);
    assert!(final_length >= optimal - 1e-9);
}

#[test]
fn smoothing_reduces_the_sharpest_turn() {
    let obstacles = wall(true);
    let valid = |q: &[f64]| !obstacles.iter().any(|r| r.contains(q));
    let motion = |a: &[f64], b: &[f64]| !obstacles.iter().any(|r| r.hits_segment(a, b));
    let mut s = settings(7);
    s.smoothing_passes = 0;
    let rough = plan(&START, &GOAL, &bounds(), &s, valid, motion).unwrap();
    s.smoothing_passes = 3;
    let smooth = plan(&START, &GOAL, &bounds(), &s, valid, motion).unwrap();
    assert_eq!(rough.shortcut_length, smooth.shortcut_length);
    assert!(smooth.waypoints.len() > rough.waypoints.len());
    assert!(
        max_turn_angle(&smooth.waypoints) < max_turn_angle(&rough.waypoints),
        "{} !< {}",
        max_turn_angle(&smooth.waypoints),
        max_turn_angle(&rough.waypoints)
    );
}

#[test]
fn same_seed_same_bytes() {
    let a = run(42, true).unwrap();
    let b = run(42, true).unwrap();
    let bits = |p: &popup_planner::rrt::RrtPath| -> Vec<u64> {
        p.waypoints.iter().flatten().map(|x| x.to_bits()).collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.iterations, b.iterations);
    // and the seed matters: some other seed explores differently
    assert!((0..5).any(|s| run(s, true).unwrap().raw_length != a.raw_length));
}

#[test]
fn closed_wall_reports_the_closest_approach() {
    match run(3, false) {
        Err(RrtError::NoPath {
            iterations,
            closest,
            distance,
            nodes,
        }) => {
            assert_eq!(iterations, 5000);
            assert!(nodes > 100);
            // the closest start-side point to the goal is just left of the wall at y = 1:
            // (4.8, 1) is 4.2 from (9, 1)
            assert!(closest[0] < 4.8, "{closest:?}");
            assert!((4.2..4.2 + 0.5).contains(&distance), "distance {distance}");
            let msg = run(3, false).unwrap_err().to_string();
            assert!(msg.contains("no path within 5000 iterations"), "{msg}");
        }
        other => panic!("expected NoPath, got {other:?}"),
    }
}

#[test]
fn free_straight_line_is_returned_without_sampling() {
    let valid = |_: &[f64]| true;
    let motion = |_: &[f64], _: &[f64]| true;
    let p = plan(&START, &GOAL, &bounds(), &settings(0), valid, motion).unwrap();
    assert_eq!(p.waypoints, vec![START.to_vec(), GOAL.to_vec()]);
    assert_eq!(p.iterations, 0);
}

#[test]
fn bad_inputs_are_errors() {
    let obstacles = wall(true);
    let valid = |q: &[f64]| !obstacles.iter().any(|r| r.contains(q));
    let motion = |a: &[f64], b: &[f64]| !obstacles.iter().any(|r| r.hits_segment(a, b));
    let inside = [5.0, 1.0];
    assert!(matches!(
        plan(&inside, &GOAL, &bounds(), &settings(0), valid, motion),
        Err(RrtError::InvalidEndpoint { which: "start", .. })
    ));
    assert!(matches!(
        plan(&START, &[11.0, 1.0], &bounds(), &settings(0), valid, motion),
        Err(RrtError::OutOfBounds {
            which: "goal",
            joint: 0,
            ..
        })
    ));
    assert!(matches!(
        plan(&START, &[1.0], &bounds(), &settings(0), valid, motion),
        Err(RrtError::Dimension { .. })
    ));
    let mut s = settings(0);
    s.step = 0.0;
    assert!(matches!(
        plan(&START, &GOAL, &bounds(), &s, valid, motion),
        Err(RrtError::Settings(_))
    ));
}

#[test]
fn settings_from_a_scene_planner_section() {
    let p = popup_model::scene::PlannerSettings {
        max_iterations: 123,
        rrt_step: 0.05,
        seed: 9,
        ..Default::default()
    };
    let s = RrtSettings::from_scene(&p);
    assert_eq!((s.max_iterations, s.step, s.seed), (123, 0.05, 9));
    assert!(s.validate().is_ok());
    assert_eq!(
        s.shortcut_attempts,
        RrtSettings::default().shortcut_attempts
    );
}
