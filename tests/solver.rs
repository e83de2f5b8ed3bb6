//! ARAP-L: fixed points, rigid motions, monotone energy, depth order after settling and posing,
//! the split solver on two threads, the overlapped halves, scripted drags, and bad pins.

#![allow(clippy::needless_range_loop)]

mod common;

use common::*;
use glam::{DVec2, DVec3};
use monster_mash::clock::{FakeClock, NoClock};
use monster_mash::mesh::Model;
use monster_mash::sketch::{PinSpec, Side, Sketch};
use monster_mash::solver::layer_order::LayerOrder;
use monster_mash::solver::overlapped::Overlapped;
use monster_mash::solver::pins::{bind, pick_grid, targets, PinError};
use monster_mash::solver::xy::XySolver;
use monster_mash::solver::z::ZSolver;
use monster_mash::solver::{ArapL, Budget, RestModel, SolverParams};
use std::sync::{mpsc, Arc};

const BIG: Budget = Budget {
    ms: f64::INFINITY,
    iterations: None,
};

fn blob_model() -> Model {
    model(&sketch(vec![part(
        "blob",
        ellipse(DVec2::new(500.0, 400.0), DVec2::new(160.0, 110.0), 200),
    )]))
    .model
}

fn settled(s: &Sketch) -> ArapL {
    let mut solver = ArapL::new(model(s).model, SolverParams::default()).unwrap();
    let (_, last) = solver.settle(60, 0.01, &NoClock).unwrap();
    assert!(last.converged, "{last:?}");
    solver
}

fn pin_spec(at: DVec2, to: Option<DVec2>) -> PinSpec {
    PinSpec {
        to,
        ..PinSpec::at(at)
    }
}

/// Binds pins on the solver's current model and sets their targets.
fn set_pins(solver: &mut ArapL, pins: &[(DVec2, DVec2)]) {
    let m = solver.posed_model();
    let grid = pick_grid(&m);
    let bound: Vec<_> = pins
        .iter()
        .map(|&(at, to)| {
            (
                bind(&m, &grid, &pin_spec(at, None)).expect("on mesh"),
                Some(to),
            )
        })
        .collect();
    let (t, conflicts) = targets(&solver.rest.model, &bound);
    assert!(conflicts.is_empty());
    solver.set_pins(&t).unwrap();
}

#[test]
fn rest_pose_is_a_fixed_point_with_zero_energy() {
    let mut solver = ArapL::new(blob_model(), SolverParams::default()).unwrap();
    let before = solver.positions();
    let r = solver.step(BIG, &NoClock).unwrap();
    let after = solver.positions();
    let moved = before
        .iter()
        .zip(&after)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(moved < 1e-6, "moved {moved} px");
    let energy = solver.energy();
    assert!(energy < 1e-9, "energy {energy}");
    assert_eq!(r.active_constraints, 0);
}

#[test]
fn moving_all_pins_rigidly_moves_the_mesh_rigidly() {
    let mut solver = ArapL::new(blob_model(), SolverParams::default()).unwrap();
    let (angle, shift) = (0.3f64, DVec2::new(40.0, -25.0));
    let centre = DVec2::new(500.0, 400.0);
    let motion = |p: DVec2| {
        let d = p - centre;
        centre
            + shift
            + DVec2::new(
                angle.cos() * d.x - angle.sin() * d.y,
                angle.sin() * d.x + angle.cos() * d.y,
            )
    };
    // Three single-vertex pins spread over the blob, moved by the rigid motion.
    let rest: Vec<DVec3> = solver.rest.rest.clone();
    let pick = |at: DVec2| {
        (0..rest.len())
            .min_by(|&a, &b| {
                rest[a]
                    .truncate()
                    .distance(at)
                    .total_cmp(&rest[b].truncate().distance(at))
            })
            .unwrap() as u32
    };
    let pins: Vec<(u32, DVec2, Option<f64>)> = [
        DVec2::new(420.0, 380.0),
        DVec2::new(590.0, 400.0),
        DVec2::new(500.0, 470.0),
    ]
    .iter()
    .map(|&a| {
        let v = pick(a);
        (v, motion(rest[v as usize].truncate()), None)
    })
    .collect();
    solver.set_pins(&pins).unwrap();
    for _ in 0..200 {
        solver.step(BIG, &NoClock).unwrap();
    }
    let rest = &solver.rest.rest;
    let now = solver.positions();
    let worst = rest
        .iter()
        .zip(&now)
        .map(|(r, p)| motion(r.truncate()).distance(p.truncate()))
        .fold(0.0, f64::max);
    assert!(
        worst < 0.05,
        "largest deviation from the rigid motion {worst} px"
    );
    solver.step(BIG, &NoClock).unwrap();
    let energy = solver.energy();
    assert!(energy < 1e-3, "energy {energy}");
}

#[test]
fn energy_does_not_increase_at_fixed_constraints() {
    let mut solver = settled(&quadruped());
    set_pins(
        &mut solver,
        &[
            (DVec2::new(300.0, 250.0), DVec2::new(230.0, 200.0)),
            (DVec2::new(500.0, 340.0), DVec2::new(500.0, 340.0)),
        ],
    );
    let mut last = f64::INFINITY;
    for i in 0..40 {
        let e = solver.xy.iterate().unwrap();
        assert!(
            e <= last * (1.0 + 1e-9) + 1e-9,
            "iteration {i}: {e} > {last}"
        );
        last = e;
    }
}

/// Share of pixels covered by two or more parts where the visible part is the one drawn in front
/// (the highest sketch index among the parts whose surfaces cover the pixel).
fn depth_order_agreement(m: &Model) -> (f64, usize) {
    let (w, h) = (1000usize, 800usize);
    let r = Raster::front_view(m, DVec2::ZERO, w, h);
    let mut cover: Vec<u64> = vec![0; w * h];
    for part in 0..m.parts.len() {
        let faces: Vec<[u32; 3]> = m
            .faces
            .iter()
            .zip(&m.face_surface)
            .filter(|(_, &s)| m.surfaces[s as usize].part == part)
            .map(|(f, _)| *f)
            .collect();
        let one = Model {
            positions: m.positions.clone(),
            face_surface: vec![0; faces.len()],
            faces,
            ..Default::default()
        };
        let covered = Raster::front_view(&one, DVec2::ZERO, w, h).covered();
        for (c, &hit) in cover.iter_mut().zip(&covered) {
            if hit {
                *c |= 1 << part;
            }
        }
    }
    let (mut agree, mut total) = (0usize, 0usize);
    for i in 0..w * h {
        if cover[i].count_ones() >= 2 && r.surface[i] != u32::MAX {
            total += 1;
            let visible = m.surfaces[r.surface[i] as usize].part as u32;
            let front = 63 - cover[i].leading_zeros();
            agree += usize::from(visible == front);
        }
    }
    (agree as f64 / total.max(1) as f64, total)
}

#[test]
fn settled_quadruped_holds_every_layering_row_and_shows_the_drawn_order() {
    let solver = settled(&quadruped());
    let z = &solver.z.z;
    let worst = solver
        .z
        .rows()
        .iter()
        .map(|r| r.violation(z))
        .fold(0.0, f64::max);
    assert!(worst <= 1e-6, "worst violation {worst} px");
    assert!(!solver.z.rows().is_empty());
    let m = solver.posed_model();
    assert_clean(&m, "settled quadruped");
    let (agreement, pixels) = depth_order_agreement(&m);
    assert!(pixels > 5000, "{pixels} overlap pixels");
    assert!(
        agreement >= 0.97,
        "depth order agrees on {agreement} of {pixels} pixels"
    );
    // Without settling the legs are rooted at z = 0 and the body hides the front legs' tops.
    let (unsettled, _) = depth_order_agreement(&model(&quadruped()).model);
    assert!(unsettled < agreement, "{unsettled} vs {agreement}");
}

fn drag(
    solver: &mut ArapL,
    at: DVec2,
    to: DVec2,
    frames: usize,
    clock: &FakeClock,
) -> Vec<(f64, usize)> {
    let m = solver.posed_model();
    let grid = pick_grid(&m);
    let b = bind(&m, &grid, &pin_spec(at, None)).unwrap();
    let anchor = bind(&m, &grid, &pin_spec(DVec2::new(500.0, 340.0), None)).unwrap();
    let mut log = Vec::new();
    for f in 0..=frames {
        let t = f as f64 / frames as f64;
        let (targets, _) = targets(
            &solver.rest.model,
            &[
                (b, Some(b.point.truncate() + (to - at) * t)),
                (anchor, None),
            ],
        );
        solver.set_pins(&targets).unwrap();
        let r = solver.step(Budget::ms(16.0), clock).unwrap();
        clock.advance(16.0);
        log.push((r.max_violation, r.numeric_factorizations));
    }
    log
}

#[test]
fn scripted_drag_keeps_depth_order_every_frame_without_refactorising() {
    let mut solver = settled(&quadruped());
    let clock = FakeClock::new();
    let log = drag(
        &mut solver,
        DVec2::new(300.0, 250.0),
        DVec2::new(220.0, 190.0),
        30,
        &clock,
    );
    assert_eq!(log[0].1, 1, "frame 0 factorises for the new pin set");
    for (f, &(violation, factorizations)) in log.iter().enumerate() {
        assert!(violation < 0.01, "frame {f}: violation {violation} px");
        if f > 0 {
            assert_eq!(factorizations, 0, "frame {f} re-factorised");
        }
    }
    solver.settle(300, 0.01, &NoClock).unwrap();
    let m = solver.posed_model();
    assert_clean(&m, "posed quadruped");
    let (agreement, pixels) = depth_order_agreement(&m);
    assert!(
        agreement >= 0.95,
        "posed depth order agrees on {agreement} of {pixels} pixels"
    );
    // The head moved toward the target.
    let head = m.parts.iter().position(|p| p.name == "head").unwrap();
    let c: DVec3 = (0..m.vertex_count())
        .filter(|&v| m.vertex_part[v] as usize == head)
        .map(|v| m.positions[v])
        .sum::<DVec3>();
    let n = m
        .vertex_part
        .iter()
        .filter(|&&p| p as usize == head)
        .count() as f64;
    let centre = (c / n).truncate();
    assert!(centre.x < 290.0 && centre.y < 250.0, "head centre {centre}");
}

#[test]
fn overlapped_halves_give_each_frame_of_the_sequential_solve_bit_for_bit() {
    let s = quadruped();
    let mut sequential = settled(&s);
    let m = sequential.posed_model();
    let grid = pick_grid(&m);
    let head = bind(&m, &grid, &pin_spec(DVec2::new(300.0, 250.0), None)).unwrap();
    let body = bind(&m, &grid, &pin_spec(DVec2::new(500.0, 340.0), None)).unwrap();
    let body_face = m.faces[body.face as usize];
    let frames = 12;
    // The head dragged, the body held with a depth target that moves too (an xyz pin): the
    // depth half must solve each frame with that frame's depth pins, not the newest.
    let pins_at = |f: usize| {
        let t = f as f64 / frames as f64;
        let (mut p, _) = targets(
            &m,
            &[
                (
                    head,
                    Some(head.point.truncate() + DVec2::new(-80.0, -60.0) * t),
                ),
                (body, None),
            ],
        );
        for pin in p.iter_mut() {
            if let Some(k) = body_face.iter().position(|&v| v == pin.0) {
                pin.2 = Some(body.corners[k].z - 6.0 * t);
            }
        }
        p
    };
    let four = Budget {
        ms: f64::INFINITY,
        iterations: Some(4),
    };
    let mut expect = Vec::new();
    for f in 0..frames {
        sequential.set_pins(&pins_at(f)).unwrap();
        expect.push((
            sequential.step(four, &NoClock).unwrap(),
            sequential.positions(),
        ));
    }
    let mut overlapped = Overlapped::new(settled(&s));
    let mut got = Vec::new();
    for f in 0..frames {
        if let Some(r) = overlapped.frame(&pins_at(f), four, &NoClock).unwrap() {
            got.push((r, overlapped.positions()));
        }
    }
    assert_eq!(got.len(), frames - 1, "the first call completes no frame");
    let (solver, last) = overlapped.finish(&NoClock).unwrap();
    got.push((last.expect("a frame in flight"), solver.positions()));
    let bits = |p: &[DVec3]| -> Vec<[u64; 3]> {
        p.iter()
            .map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()])
            .collect()
    };
    for (f, ((re, pe), (rg, pg))) in expect.iter().zip(&got).enumerate() {
        assert!(bits(pe) == bits(pg), "frame {f}: positions differ");
        assert_eq!(
            (re.iterations, re.active_constraints, re.converged),
            (rg.iterations, rg.active_constraints, rg.converged),
            "frame {f}"
        );
        assert_eq!(
            re.max_violation.to_bits(),
            rg.max_violation.to_bits(),
            "frame {f}"
        );
    }
    // The drag moved the head and the depth pin held the body's point.
    let (first, last) = (&expect[0].1, &expect[frames - 1].1);
    let v = m.faces[head.face as usize][0] as usize;
    let moved = (last[v] - first[v]).truncate();
    assert!(moved.length() > 20.0, "head moved {moved}");
    let t = (frames - 1) as f64 / frames as f64;
    for (k, &v) in body_face.iter().enumerate() {
        let dz = last[v as usize].z - (body.corners[k].z - 6.0 * t);
        assert!(dz.abs() < 1e-3, "depth pin off by {dz} px");
    }
}

#[test]
fn split_solvers_on_two_threads_converge_to_the_combined_answer() {
    let s = quadruped();
    let pins = [
        (DVec2::new(300.0, 250.0), DVec2::new(250.0, 210.0)),
        (DVec2::new(500.0, 340.0), DVec2::new(510.0, 345.0)),
    ];
    // Combined, one thread.
    let mut combined = settled(&s);
    set_pins(&mut combined, &pins);
    for _ in 0..150 {
        combined.step(BIG, &NoClock).unwrap();
    }
    let expect = combined.positions();

    // Split: the same settled start and pins, xy and z on their own threads.
    let start = settled(&s);
    let mut pinned = settled(&s);
    set_pins(&mut pinned, &pins);
    let xy_targets: Vec<(u32, DVec2)> = {
        let m = start.posed_model();
        let grid = pick_grid(&m);
        let bound: Vec<_> = pins
            .iter()
            .map(|&(at, to)| (bind(&m, &grid, &pin_spec(at, None)).unwrap(), Some(to)))
            .collect();
        targets(&start.rest.model, &bound)
            .0
            .into_iter()
            .map(|(v, t, _)| (v, t))
            .collect()
    };
    let rest: Arc<RestModel> = Arc::clone(&start.rest);
    let symbolic = rest.analyse().unwrap();
    let mut xy = XySolver::new(Arc::clone(&rest), &symbolic).unwrap();
    let mut z = ZSolver::new(Arc::clone(&rest), &symbolic).unwrap();
    xy.xy = start.xy.xy.clone();
    z.z = start.z.z.clone();
    xy.set_pins(&xy_targets).unwrap();
    let (to_z, from_xy) = mpsc::channel::<Vec<DVec2>>();
    let xy_thread = std::thread::spawn(move || {
        let mut rng = Rng(7);
        for _ in 0..150 {
            xy.step(BIG, &NoClock).unwrap();
            std::thread::sleep(std::time::Duration::from_micros(rng.next_u64() % 1500));
            let _ = to_z.send(xy.xy.clone());
        }
        xy.xy
    });
    let z_thread = std::thread::spawn(move || {
        let mut rng = Rng(11);
        let mut latest = None;
        loop {
            // Take whatever is newest, as a worker would.
            let mut done = false;
            loop {
                match from_xy.try_recv() {
                    Ok(v) => latest = Some(v),
                    Err(mpsc::TryRecvError::Empty) => break,
                    Err(mpsc::TryRecvError::Disconnected) => {
                        done = true;
                        break;
                    }
                }
            }
            if let Some(v) = latest.take() {
                z.set_xy(&v);
                z.step(BIG, &NoClock).unwrap();
            }
            if done {
                z.step(BIG, &NoClock).unwrap();
                return z.z;
            }
            std::thread::sleep(std::time::Duration::from_micros(rng.next_u64() % 2500));
        }
    });
    let xy_final = xy_thread.join().unwrap();
    let z_final = z_thread.join().unwrap();
    let worst = expect
        .iter()
        .zip(xy_final.iter().zip(&z_final))
        .map(|(e, (p, &zz))| e.distance(p.extend(zz)))
        .fold(0.0, f64::max);
    assert!(
        worst < 0.05,
        "split and combined differ by up to {worst} px"
    );
}

#[test]
fn full_rotations_pose_without_breaking_the_surface() {
    let params = SolverParams {
        full_rotations: true,
        ..Default::default()
    };
    let mut solver = ArapL::new(model(&quadruped()).model, params).unwrap();
    solver.settle(60, 0.01, &NoClock).unwrap();
    set_pins(
        &mut solver,
        &[(DVec2::new(300.0, 250.0), DVec2::new(250.0, 210.0))],
    );
    for _ in 0..30 {
        solver.step(BIG, &NoClock).unwrap();
        assert!(solver.energy().is_finite());
    }
    assert_clean(&solver.posed_model(), "full rotations");
}

#[test]
fn bad_pins_give_clear_results() {
    let solver = settled(&quadruped());
    let m = solver.posed_model();
    let grid = pick_grid(&m);
    let off = bind(&m, &grid, &pin_spec(DVec2::new(5.0, 5.0), None));
    assert!(matches!(off, Err(PinError::OffMesh(_))), "{off:?}");
    let mut named = pin_spec(DVec2::new(300.0, 250.0), None);
    named.part = Some("tail".into());
    assert!(matches!(
        bind(&m, &grid, &named),
        Err(PinError::NotOnPart(_))
    ));
    named.part = Some("head".into());
    assert!(bind(&m, &grid, &named).is_ok());
    // Two pins on the same spot pulled apart conflict; the first wins.
    let a = bind(&m, &grid, &pin_spec(DVec2::new(500.0, 340.0), None)).unwrap();
    let (t, conflicts) = targets(
        &solver.rest.model,
        &[
            (a, Some(DVec2::new(450.0, 340.0))),
            (a, Some(DVec2::new(560.0, 340.0))),
        ],
    );
    assert_eq!(conflicts, vec![(0, 1)]);
    assert_eq!(t.len(), 3);
    let mut s2 = solver;
    s2.set_pins(&t).unwrap();
    s2.step(BIG, &NoClock).unwrap();
    assert!(s2.energy().is_finite() && s2.positions().iter().all(|p| p.is_finite()));
}

#[test]
fn a_mesh_with_no_interior_vertices_does_not_break_the_solver() {
    // A tetrahedron-like closed surface: four vertices, all on the "contour".
    let m = Model {
        positions: vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(10.0, 0.0, 0.0),
            DVec3::new(0.0, 10.0, 0.0),
            DVec3::new(0.0, 0.0, 10.0),
        ],
        faces: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        face_surface: vec![0; 4],
        surfaces: vec![monster_mash::mesh::Surface {
            part: 0,
            side: Side::Front,
        }],
        parts: vec![monster_mash::mesh::ModelPart {
            name: "t".into(),
            sketch_index: 0,
            inflation: 1.0,
            stiffness: 1.0,
            breathing: None,
        }],
        vertex_part: vec![0; 4],
        vertex_role: vec![monster_mash::mesh::VertexRole::Contour; 4],
        ..Default::default()
    };
    let mut solver = ArapL::new(m, SolverParams::default()).unwrap();
    solver.set_pins(&[(0, DVec2::new(5.0, 5.0), None)]).unwrap();
    for _ in 0..10 {
        solver.step(BIG, &NoClock).unwrap();
        assert!(solver.energy().is_finite());
    }
    assert!(solver.positions().iter().all(|p| p.is_finite()));
    // Every vertex pinned: nothing left to solve, still fine.
    let all: Vec<_> = (0..4)
        .map(|v| (v, DVec2::new(v as f64, 1.0), None))
        .collect();
    solver.set_pins(&all).unwrap();
    solver.step(BIG, &NoClock).unwrap();
    assert_eq!(solver.positions()[2].truncate(), DVec2::new(2.0, 1.0));
}

#[test]
fn xyz_pins_hold_depth_too_and_xy_pins_leave_it_free() {
    let mut solver = settled(&quadruped());
    let rest = solver.positions();
    // Front-most body points near two spots.
    let front_near = |c: DVec2| {
        (0..rest.len())
            .filter(|&v| rest[v].truncate().distance(c) < 6.0)
            .min_by(|&a, &b| rest[a].z.total_cmp(&rest[b].z))
            .unwrap() as u32
    };
    let (a, b) = (
        front_near(DVec2::new(470.0, 330.0)),
        front_near(DVec2::new(560.0, 330.0)),
    );
    let (pa, pb) = (rest[a as usize], rest[b as usize]);
    solver
        .set_pins(&[
            (a, pa.truncate(), Some(pa.z)),
            (b, pb.truncate(), Some(pb.z - 15.0)),
        ])
        .unwrap();
    for _ in 0..20 {
        solver.step(BIG, &NoClock).unwrap();
    }
    let now = solver.positions();
    assert!((now[a as usize].z - pa.z).abs() < 1e-6);
    assert!(
        (now[b as usize].z - (pb.z - 15.0)).abs() < 1e-6,
        "{}",
        now[b as usize].z
    );
    // Depth is free again once b is an xy pin: it relaxes back toward the settled relief.
    solver
        .set_pins(&[(a, pa.truncate(), Some(pa.z)), (b, pb.truncate(), None)])
        .unwrap();
    for _ in 0..20 {
        solver.step(BIG, &NoClock).unwrap();
    }
    let free = solver.positions()[b as usize];
    assert!(
        (free.z - pb.z).abs() < 1.0,
        "z {} vs settled {}",
        free.z,
        pb.z
    );
}

#[test]
fn a_vertex_listed_twice_in_a_pin_set_is_held_once() {
    // Two pins 7 px apart whose triangles share a vertex, both held still, given to the solver
    // as their raw corner lists (the shared vertex twice, as a page building its own targets
    // would): nothing may move.
    let mut solver = settled(&quadruped());
    let m = solver.posed_model();
    let grid = pick_grid(&m);
    let a = bind(&m, &grid, &pin_spec(DVec2::new(500.0, 340.0), None)).unwrap();
    let fa = m.faces[a.face as usize];
    let b = (0..16)
        .map(|k| {
            let angle = k as f64 / 16.0 * std::f64::consts::TAU;
            DVec2::new(500.0, 340.0) + 7.0 * DVec2::new(angle.cos(), angle.sin())
        })
        .filter_map(|at| bind(&m, &grid, &pin_spec(at, None)).ok())
        .find(|b| {
            let fb = m.faces[b.face as usize];
            b.face != a.face && fb.iter().any(|v| fa.contains(v))
        })
        .expect("a pin 7 px away on a triangle sharing a vertex");
    let corners = |p: monster_mash::solver::pins::PinBinding| {
        let f = m.faces[p.face as usize];
        (0..3).map(|k| (f[k], p.corners[k])).collect::<Vec<_>>()
    };
    let before = solver.positions();
    let raw: Vec<(u32, DVec2, Option<f64>)> = corners(a)
        .into_iter()
        .chain(corners(b))
        .map(|(v, c)| (v, c.truncate(), None))
        .collect();
    assert!(raw.len() == 6, "{raw:?}");
    let worst_move = |solver: &ArapL| {
        solver
            .positions()
            .iter()
            .zip(&before)
            .map(|(p, q)| p.distance(*q))
            .fold(0.0, f64::max)
    };
    solver.set_pins(&raw).unwrap();
    for _ in 0..8 {
        solver.step(BIG, &NoClock).unwrap();
    }
    let moved = worst_move(&solver);
    assert!(moved < 0.01, "xy pins: a vertex moved {moved} px");
    // The same as xyz pins: depth is held once per vertex too.
    let raw_xyz: Vec<_> = corners(a)
        .into_iter()
        .chain(corners(b))
        .map(|(v, c)| (v, c.truncate(), Some(c.z)))
        .collect();
    solver.set_pins(&raw_xyz).unwrap();
    for _ in 0..8 {
        solver.step(BIG, &NoClock).unwrap();
    }
    let moved = worst_move(&solver);
    assert!(moved < 0.01, "xyz pins: a vertex moved {moved} px");
}

/// A grid Laplacian plus a varying diagonal: SPD, with a non-trivial ordering and fill.
fn grid_system(side: usize) -> (monster_mash::linalg::sparse_spd::SpdPattern, Vec<f64>) {
    use monster_mash::linalg::sparse_spd::SpdPattern;
    let n = side * side;
    let mut edges = Vec::new();
    for r in 0..side {
        for c in 0..side {
            let v = r * side + c;
            if c + 1 < side {
                edges.push((v, v + 1));
            }
            if r + 1 < side {
                edges.push((v, v + side));
            }
            if c + 1 < side && r + 1 < side {
                edges.push((v, v + side + 1));
            }
        }
    }
    let pattern = SpdPattern::from_edges(n, edges.iter().copied());
    let mut values = vec![0.0; pattern.nnz()];
    for (k, &(i, j)) in edges.iter().enumerate() {
        let w = 1.0 + (k % 7) as f64 * 0.25;
        values[pattern.index(i, j).unwrap()] -= w;
        values[pattern.diagonal(i)] += w;
        values[pattern.diagonal(j)] += w;
    }
    for v in 0..n {
        values[pattern.diagonal(v)] += 1e-3 * (1 + v % 5) as f64;
    }
    (pattern, values)
}

#[test]
fn the_factors_solve_layouts_all_give_the_solution() {
    use monster_mash::linalg::sparse_spd::SpdFactor;
    let (pattern, values) = grid_system(23);
    let n = pattern.size();
    let mut f = SpdFactor::analyse(pattern.clone()).unwrap();
    f.factor(&values).unwrap();
    let rhs = |c: usize, v: usize| ((v * 31 + c * 17) % 13) as f64 - 6.0;
    // Residual of one column (column-major `x`).
    let residual = |x: &[f64], c: usize| {
        let mut ax = vec![0.0; n];
        pattern.mul_add(&values, x, &mut ax);
        (0..n)
            .map(|v| (ax[v] - rhs(c, v)).abs())
            .fold(0.0, f64::max)
    };
    let mut work = Vec::new();
    for k in [1usize, 2, 3, 5, 16, 19] {
        let mut b: Vec<f64> = (0..k * n).map(|i| rhs(i / n, i % n)).collect();
        f.solve_in_place_with(&mut b, k, &mut work).unwrap();
        for c in 0..k {
            let r = residual(&b[c * n..(c + 1) * n], c);
            assert!(r < 1e-9, "{k} columns, column {c}: residual {r}");
        }
        if k <= 16 {
            // Interleaved by vertex: the same solution.
            let mut bi: Vec<f64> = (0..k * n).map(|i| rhs(i % k, i / k)).collect();
            f.solve_interleaved(&mut bi, k, &mut work).unwrap();
            for i in 0..k * n {
                let want = b[(i % k) * n + i / k];
                assert!(
                    (bi[i] - want).abs() < 1e-9,
                    "interleaved {k}: {} vs {want}",
                    bi[i]
                );
            }
        }
    }
    // The two halves apart: forward then backward is the whole solve.
    let b: Vec<f64> = (0..n).map(|v| rhs(0, v)).collect();
    let mut w = Vec::new();
    f.forward_permuted(&b, &mut w).unwrap();
    let mut x = vec![0.0; n];
    f.backward_into(&mut w, &mut x).unwrap();
    assert!(residual(&x, 0) < 1e-9);
    // Unit columns along elimination-tree paths: (A⁻¹)_uv as the dot product over the common
    // prefix, against whole solves.
    let mut scratch = vec![0.0; n];
    let paths: Vec<(Vec<u32>, Vec<f64>)> = [0u32, 7, 100, 263, 264, (n - 1) as u32]
        .iter()
        .map(|&v| {
            let (mut nodes, mut vals) = (Vec::new(), Vec::new());
            f.unit_forward(v, &mut scratch, &mut nodes, &mut vals)
                .unwrap();
            assert!(nodes.len() < n, "a path is not the whole matrix");
            (nodes, vals)
        })
        .collect();
    assert!(scratch.iter().all(|&s| s == 0.0), "scratch left as zeros");
    let vs = [0usize, 7, 100, 263, 264, n - 1];
    for (a, &u) in vs.iter().enumerate() {
        let mut e = vec![0.0; n];
        e[u] = 1.0;
        f.solve_in_place(&mut e, 1).unwrap();
        for (b, &v) in vs.iter().enumerate() {
            let (an, av) = &paths[a];
            let (bn, bv) = &paths[b];
            let common = an.iter().zip(bn).take_while(|(x, y)| x == y).count();
            let g: f64 = av[..common]
                .iter()
                .zip(&bv[..common])
                .map(|(x, y)| x * y)
                .sum();
            assert!(
                (g - e[v]).abs() < 1e-10 * e[u].abs().max(1.0),
                "A⁻¹[{u}][{v}]: path {g} vs solve {}",
                e[v]
            );
        }
    }
}

#[test]
fn the_updated_face_grid_finds_the_same_layering_rows_as_a_rebuild_on_a_drag() {
    use monster_mash::solver::layering::LayerSearch;
    let mut solver = settled(&quadruped());
    let clock = FakeClock::new();
    let rest = Arc::clone(&solver.rest);
    let m = solver.posed_model();
    let grid = pick_grid(&m);
    let (at, to) = (DVec2::new(300.0, 250.0), DVec2::new(200.0, 170.0));
    let b = bind(&m, &grid, &pin_spec(at, None)).unwrap();
    let mut updated = LayerSearch::new(&rest);
    let frames = 40;
    let mut total_rows = 0;
    let compare = |updated: &mut LayerSearch, xy: &[DVec2], z: &[f64], label: &str| {
        let (mut kept, mut fresh) = (Vec::new(), Vec::new());
        updated.rows(&rest, xy, z, &LayerOrder::drawn(), &mut kept);
        LayerSearch::new(&rest).rows(&rest, xy, z, &LayerOrder::drawn(), &mut fresh);
        assert_eq!(kept, fresh, "{label}: rows differ");
        kept.len()
    };
    for f in 0..=frames {
        // Out and back, so faces cross cells both ways.
        let t = 1.0 - (2.0 * f as f64 / frames as f64 - 1.0).abs();
        let (tg, _) = targets(
            &rest.model,
            &[(b, Some(b.point.truncate() + (to - at) * t))],
        );
        solver.set_pins(&tg).unwrap();
        solver.step(Budget::ms(16.0), &clock).unwrap();
        clock.advance(16.0);
        let p = solver.positions();
        let xy: Vec<DVec2> = p.iter().map(|q| q.truncate()).collect();
        let z: Vec<f64> = p.iter().map(|q| q.z).collect();
        total_rows += compare(&mut updated, &xy, &z, &format!("frame {f}"));
    }
    assert!(
        total_rows > 100 * frames,
        "{total_rows} rows in {frames} frames"
    );
    assert!(
        updated.grid_rebuilds() < 4,
        "{} rebuilds in {frames} frames: the grid was not updated in place",
        updated.grid_rebuilds()
    );
    // A jump far off the grid rebuilds it, a vertex gone non-finite drops its faces, and the
    // way back still agrees.
    let p = solver.positions();
    let mut xy: Vec<DVec2> = p
        .iter()
        .map(|q| q.truncate() + DVec2::new(5000.0, -3000.0))
        .collect();
    let z: Vec<f64> = p.iter().map(|q| q.z).collect();
    let before = updated.grid_rebuilds();
    compare(&mut updated, &xy, &z, "far away");
    assert_eq!(updated.grid_rebuilds(), before + 1);
    xy[rest.contour[0].0 as usize] = DVec2::NAN;
    compare(&mut updated, &xy, &z, "one vertex not finite");
    let xy: Vec<DVec2> = p.iter().map(|q| q.truncate()).collect();
    compare(&mut updated, &xy, &z, "back");
}
