//! What passes between the workers, natively: the model one worker builds and hands to the
//! other (a byte packet, checked on arrival), and the pins bound once on the settled model.

mod common;

use common::{quadruped, Rng};
use glam::DVec2;
use monster_mash::clock::NoClock;
use monster_mash::mesh::packet::{decode, encode};
use monster_mash::mesh::Model;
use monster_mash::reconstruct::{reconstruct, ReconstructParams};
use monster_mash::solver::pin_set::{PinRequest, PinSet, PinsMessage};
use monster_mash::solver::{ArapL, SolverParams};

#[test]
fn a_model_handed_over_is_the_model_built() {
    let m = reconstruct(&quadruped(), &ReconstructParams::default(), &NoClock)
        .unwrap()
        .model;
    let bytes = encode(&m);
    assert_eq!(decode(&bytes).unwrap(), m);
}

#[test]
fn a_damaged_packet_is_refused_never_trusted() {
    let m = reconstruct(
        &quadruped(),
        &ReconstructParams::with_density(30.0),
        &NoClock,
    )
    .unwrap()
    .model;
    let bytes = encode(&m);
    let mut rng = Rng(7);
    // Per kind of damage: (tried, refused).
    let mut count = [(0usize, 0usize); 3];
    for k in 0..3000 {
        let mut b = bytes.clone();
        match k % 3 {
            0 => b.truncate((rng.next_u64() as usize) % b.len()),
            1 => {
                let i = (rng.next_u64() as usize) % b.len();
                b[i] ^= 1 << (rng.next_u64() % 8);
            }
            _ => {
                let i = 8 + (rng.next_u64() as usize) % 64;
                b[i] = 0xff;
            }
        }
        count[k % 3].0 += 1;
        match decode(&b) {
            Err(e) => {
                count[k % 3].1 += 1;
                assert!(e
                    .to_string()
                    .starts_with("the model could not be handed over"));
            }
            // A flip inside a coordinate can still be a valid model: then every index is in
            // range and every position finite (they were checked).
            Ok(d) => {
                let n = d.positions.len() as u32;
                assert!(d.faces.iter().flatten().all(|&v| v < n));
                assert!(d.positions.iter().all(|p| p.is_finite()));
            }
        }
    }
    // Every truncation is refused. (The share of flips and overwrites refused depends on the
    // mesh: most land inside a coordinate, which stays a valid model, so only the structural
    // bytes are checked below, one by one.)
    assert_eq!(count[0].1, count[0].0, "{count:?}");
    assert!(count[1].1 > 0 && count[2].1 > 0, "{count:?}");
    // The vertex count made larger than the packet holds.
    for i in [10, 11] {
        let mut b = bytes.clone();
        b[i] = 0xff;
        assert!(decode(&b).is_err(), "byte {i}");
    }
    // A face corner made out of range, anywhere in the face list: the face section starts
    // where a packet of the same model without faces (and without the seams and attachments
    // after them: two zero counts) has its face count.
    let bare = Model {
        faces: Vec::new(),
        face_surface: Vec::new(),
        seams: Vec::new(),
        attachments: Vec::new(),
        ..m.clone()
    };
    let faces_at = encode(&bare).len() - 8;
    for f in (0..m.faces.len()).step_by(97) {
        for corner in 0..3 {
            let mut b = bytes.clone();
            b[faces_at + 16 * f + 4 * corner + 3] = 0x80;
            assert!(decode(&b).is_err(), "face {f} corner {corner}");
        }
    }
}

#[test]
fn pins_bind_once_per_model_and_a_moved_at_binds_again() {
    let m = reconstruct(&quadruped(), &ReconstructParams::default(), &NoClock)
        .unwrap()
        .model;
    let mut s = ArapL::new(m, SolverParams::default()).unwrap();
    s.settle(60, 0.01, &NoClock).unwrap();
    let mut pins = PinSet::new(s.posed_model());
    let pin = |id, at: [f64; 2], to: [f64; 2], part: Option<&str>| PinRequest {
        id,
        at,
        to,
        side: monster_mash::sketch::Side::Front,
        part: part.map(str::to_string),
    };
    let msg = PinsMessage {
        pins: vec![
            pin(1, [500.0, 340.0], [480.0, 340.0], None),
            pin(2, [400.0, 470.0], [400.0, 470.0], Some("frontLegL")),
            pin(3, [400.0, 470.0], [400.0, 470.0], Some("no-such-part")),
        ],
        pulls: vec![],
    };
    let t = pins.targets(&msg);
    assert_eq!(t.lost, vec![3]);
    // Each vertex once; pin 1's triangle is moved by (−20, 0) from its rest corners.
    let mut vs: Vec<u32> = t.targets.iter().map(|&(v, _)| v).collect();
    vs.sort_unstable();
    vs.dedup();
    assert_eq!(vs.len(), t.targets.len());
    assert_eq!(t.targets.len(), 6);
    let rest = pins.model().positions_2d();
    let moved: Vec<DVec2> = t.targets[..3]
        .iter()
        .map(|&(v, xy)| xy - rest[v as usize])
        .collect();
    assert!(
        moved
            .iter()
            .all(|d| d.distance(DVec2::new(-20.0, 0.0)) < 1e-9),
        "{moved:?}"
    );
    // Pin 2 is on the part named, whatever is front-most there.
    let model = pins.model().clone();
    assert!(t.targets[3..]
        .iter()
        .all(|&(v, _)| model.parts[model.vertex_part[v as usize] as usize].name == "frontLegL"));
    // Moving `to` keeps the binding; moving `at` binds again.
    let mut again = msg.clone();
    again.pins[0].to = [470.0, 330.0];
    let t2 = pins.targets(&again);
    assert_eq!(t2.targets[0].0, t.targets[0].0);
    again.pins[0].at = [300.0, 250.0];
    let t3 = pins.targets(&again);
    assert_ne!(t3.targets[0].0, t.targets[0].0);
}
