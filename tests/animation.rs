//! Recording and playback of pin motions: fixed time base, loop closure, phase alignment with
//! the master, time scaling, and what happens to bad input.

use glam::DVec2;
use monster_mash::animation::{RecordError, RecordMode, Timeline, Track, SAMPLE_RATE_HZ};
use std::f64::consts::PI;

/// A pin going round a circle of radius 50 px once per `period` s.
fn circle(t: f64, period: f64) -> DVec2 {
    let a = 2.0 * PI * t / period;
    DVec2::new(300.0 + 50.0 * a.cos(), 200.0 + 50.0 * a.sin())
}

/// Records `pins` following `f(t)` for `seconds` of wall time at `fps` frames per second.
fn record(
    tl: &mut Timeline,
    pins: &[usize],
    seconds: f64,
    fps: f64,
    mode: RecordMode,
    f: impl Fn(usize, f64) -> DVec2,
) -> Result<Vec<usize>, RecordError> {
    let at = |t: f64| pins.iter().map(|&p| f(p, t)).collect::<Vec<_>>();
    tl.begin_recording(pins, &at(0.0), mode)?;
    let frames = (seconds * fps).round() as usize;
    for k in 1..=frames {
        tl.record(1.0 / fps, &at(k as f64 / fps));
    }
    tl.end_recording()
}

/// A timeline for `pins` pins whose pin 0 (the master) went once round the circle in 1 s.
fn with_master(pins: usize) -> Timeline {
    let mut tl = Timeline::new(pins);
    record(&mut tl, &[0], 1.0, 60.0, RecordMode::Overwrite, |_, t| {
        circle(t, 1.0)
    })
    .unwrap();
    tl
}

fn max_cyclic_step(t: &Track) -> f64 {
    (0..t.len())
        .map(|i| t.sample(i).distance(t.sample(i + 1)))
        .fold(0.0, f64::max)
}

#[test]
fn the_recorded_motion_does_not_depend_on_the_frame_rate() {
    let mut slow = Timeline::new(1);
    let mut fast = Timeline::new(1);
    record(&mut slow, &[0], 2.0, 30.0, RecordMode::Overwrite, |_, t| {
        circle(t, 2.0)
    })
    .unwrap();
    record(
        &mut fast,
        &[0],
        2.0,
        144.0,
        RecordMode::Overwrite,
        |_, t| circle(t, 2.0),
    )
    .unwrap();
    let (a, b) = (slow.track(0).unwrap(), fast.track(0).unwrap());
    assert_eq!(a.len(), (2.0 * SAMPLE_RATE_HZ) as usize + 1);
    assert_eq!(a.len(), b.len(), "same wall time, same number of samples");
    assert!((a.duration_s() - 2.0).abs() < 0.02);
    // Away from the smoothed seam the samples are the motion itself (chord sag at 30 fps is
    // 50 px · (1 − cos(π/60)) ≈ 0.07 px).
    for i in 10..a.len() - 10 {
        let truth = circle(i as f64 / SAMPLE_RATE_HZ, 2.0);
        assert!(a.sample(i).distance(truth) < 0.1, "sample {i} at 30 fps");
        assert!(b.sample(i).distance(truth) < 0.1, "sample {i} at 144 fps");
    }
}

#[test]
fn playback_follows_wall_time_and_loops_without_a_jump() {
    let tl = with_master(1);
    let cycle = tl.cycle_s().unwrap();
    assert_eq!(tl.master(), Some(0));
    // Playback starts at the start of the motion.
    assert!(tl.positions()[0].unwrap().distance(circle(0.0, 1.0)) < 3.0);
    // A quarter cycle in one step or in 37 uneven steps: the same place.
    let mut one = tl.clone();
    one.advance(0.25 * cycle);
    let weights: Vec<f64> = (0..37)
        .map(|k| if k % 2 == 0 { 0.5 } else { 1.5 })
        .collect();
    let total: f64 = weights.iter().sum();
    let mut many = tl.clone();
    for w in &weights {
        many.advance(0.25 * cycle * w / total);
    }
    let p1 = one.positions()[0].unwrap();
    let p2 = many.positions()[0].unwrap();
    assert!(p1.distance(p2) < 1e-6, "{p1} vs {p2}");
    assert!(
        p1.distance(circle(0.25 * cycle, 1.0)) < 0.5,
        "a quarter cycle in: {p1}"
    );
    // A whole cycle later it is back where it started, and every step around the loop
    // (including last → first) is one sample's worth of motion.
    let mut round = tl.clone();
    round.advance(cycle);
    assert!(
        round.positions()[0]
            .unwrap()
            .distance(tl.positions()[0].unwrap())
            < 1e-6
    );
    let expected_step = 2.0 * PI * 50.0 / (SAMPLE_RATE_HZ * cycle);
    assert!(max_cyclic_step(tl.track(0).unwrap()) < 1.5 * expected_step);
    // Paused, the clock stands still.
    let mut paused = tl.clone();
    paused.set_playing(false);
    paused.advance(0.3);
    assert_eq!(paused.time_s(), tl.time_s());
}

#[test]
fn an_open_motion_is_closed_by_a_smooth_blend() {
    let mut tl = Timeline::new(1);
    // A straight line 0 → 120 px in one second: the loop has to jump back.
    record(&mut tl, &[0], 1.0, 60.0, RecordMode::Overwrite, |_, t| {
        DVec2::new(100.0 + 120.0 * t, 100.0)
    })
    .unwrap();
    let t = tl.track(0).unwrap();
    let raw_jump = 120.0;
    let step = max_cyclic_step(t);
    assert!(step < 0.25 * raw_jump, "largest step {step:.1} px");
    // Only the seam is touched: the middle is the line.
    for i in 15..t.len() - 15 {
        let truth = 100.0 + 120.0 * i as f64 / SAMPLE_RATE_HZ;
        assert!((t.sample(i).x - truth).abs() < 1e-6);
    }
}

#[test]
fn overwrite_recording_is_phase_aligned_with_the_master() {
    let mut tl = with_master(2);
    let len = tl.track(0).unwrap().len();
    tl.advance(0.25 * tl.cycle_s().unwrap());
    let start_phase = tl.phase();
    let rest = DVec2::new(600.0, 400.0);
    // Pin 1 goes down and back up for 0.4 s, starting a quarter into the cycle.
    let bump = |t: f64| rest + DVec2::new(0.0, 80.0 * (PI * t / 0.4).sin());
    let out = record(&mut tl, &[1], 0.4, 50.0, RecordMode::Overwrite, |_, t| {
        bump(t)
    })
    .unwrap();
    assert_eq!(out, vec![1]);
    let t1 = tl.track(1).unwrap();
    assert_eq!(t1.len(), len, "a track of the master's length");
    assert_eq!(tl.master(), Some(0));
    let start = start_phase * len as f64; // in slots, fractional
                                          // Mid-recording slots hold the motion at their own time since the start (to within the
                                          // chord sag at 50 fps), not up to a sample early.
    for slot in (start.ceil() as usize + 8)..(start.ceil() as usize + 17) {
        let truth = bump((slot as f64 - start) / SAMPLE_RATE_HZ);
        assert!(
            t1.sample(slot).distance(truth) < 0.3,
            "slot {slot}: {} vs {truth}",
            t1.sample(slot)
        );
    }
    // Far from the recorded stretch the pin rests where it started.
    let far = (start as usize + len / 2 + 10) % len;
    assert!(t1.sample(far).distance(rest) < 1e-9);
    // Played back, pin 1 is where it was 0.25 s into the take (on the bump's way back up, where
    // a sample of phase error would show as ~4 px, and clear of both smoothed seams) when the
    // master is 0.25 s past the start.
    let mut play = tl.clone();
    let now = play.phase();
    let target = (start_phase + 0.25 / play.cycle_s().unwrap()).rem_euclid(1.0);
    play.advance((target - now).rem_euclid(1.0) * play.cycle_s().unwrap());
    let p = play.positions()[1].unwrap();
    assert!(p.distance(bump(0.25)) < 0.5, "{p} vs {}", bump(0.25));
}

#[test]
fn time_scaled_recording_keeps_its_length_and_loops_once_per_cycle() {
    let mut tl = with_master(2);
    record(&mut tl, &[1], 2.0, 60.0, RecordMode::TimeScaled, |_, t| {
        circle(t, 2.0) + DVec2::new(300.0, 0.0)
    })
    .unwrap();
    assert_eq!(tl.master(), Some(0));
    let t1 = tl.track(1).unwrap();
    assert_eq!(t1.len(), 121);
    // Sample 60 of 121 (1 s into the two-second motion) plays 60/121 into the master cycle.
    assert!(
        t1.at_phase(60.0 / 121.0)
            .distance(circle(1.0, 2.0) + DVec2::new(300.0, 0.0))
            < 1e-6
    );
    assert!((tl.cycle_s().unwrap() - 61.0 / SAMPLE_RATE_HZ).abs() < 1e-9);
}

#[test]
fn a_click_records_nothing_and_keeps_the_old_motion() {
    let mut tl = with_master(1);
    let before = tl.track(0).unwrap().clone();
    let err = record(&mut tl, &[0], 0.05, 60.0, RecordMode::Overwrite, |_, _| {
        DVec2::ZERO
    })
    .unwrap_err();
    assert_eq!(err, RecordError::TooShort);
    assert_eq!(tl.track(0), Some(&before));
    // Cancelling leaves it too.
    tl.begin_recording(&[0], &[DVec2::ZERO], RecordMode::Overwrite)
        .unwrap();
    tl.record(0.5, &[DVec2::new(10.0, 0.0)]);
    tl.cancel_recording();
    assert_eq!(tl.track(0), Some(&before));
    // Bad requests are refused.
    assert_eq!(
        tl.begin_recording(&[], &[], RecordMode::Overwrite),
        Err(RecordError::NothingToRecord)
    );
    assert_eq!(
        tl.begin_recording(&[3], &[DVec2::ZERO], RecordMode::Overwrite),
        Err(RecordError::BadPin(3))
    );
}

#[test]
fn the_pins_being_recorded_are_left_to_the_user() {
    let mut tl = with_master(2);
    tl.begin_recording(&[0], &[DVec2::ZERO], RecordMode::Overwrite)
        .unwrap();
    assert!(tl.positions()[0].is_none());
    // Re-recording the master keeps the clock's cycle meanwhile and the pin stays master.
    assert!((tl.cycle_s().unwrap() - 61.0 / SAMPLE_RATE_HZ).abs() < 1e-9);
    assert_eq!(tl.master(), Some(0));
    for k in 1..=90 {
        tl.record(1.0 / 60.0, &[DVec2::new(k as f64, 0.0)]);
    }
    // The trajectory shown while recording is what has been recorded so far.
    let (shown, _) = tl.trajectory(0).unwrap();
    assert_eq!(shown.len(), 91);
    tl.end_recording().unwrap();
    assert_eq!(tl.master(), Some(0));
    assert_eq!(
        tl.track(0).unwrap().len(),
        91,
        "the master's new length sets the cycle"
    );
    assert!((tl.cycle_s().unwrap() - 91.0 / 60.0).abs() < 1e-9);
}

#[test]
fn the_master_after_a_deletion_is_the_oldest_remaining() {
    let mut tl = Timeline::new(3);
    record(&mut tl, &[1], 1.0, 60.0, RecordMode::Overwrite, |_, t| {
        circle(t, 1.0)
    })
    .unwrap();
    record(&mut tl, &[2], 1.5, 60.0, RecordMode::TimeScaled, |_, t| {
        circle(t, 1.5)
    })
    .unwrap();
    record(&mut tl, &[0], 0.5, 60.0, RecordMode::TimeScaled, |_, t| {
        circle(t, 0.5)
    })
    .unwrap();
    assert_eq!(tl.master(), Some(1));
    assert!(tl.remove(&[1]));
    assert_eq!(tl.master(), Some(2), "recorded second, so next in line");
    assert!((tl.cycle_s().unwrap() - 91.0 / 60.0).abs() < 1e-9);
    assert!(!tl.remove(&[1]), "already gone");
    // Round trip through the file keeps the order, and so the master.
    let json = serde_json::to_string(tl.tracks()).unwrap();
    let mut again = Timeline::new(0);
    again
        .set_tracks(serde_json::from_str(&json).unwrap())
        .unwrap();
    assert_eq!(again.master(), Some(2));
}

#[test]
fn offset_translate_and_paste() {
    let mut tl = with_master(3);
    let original = tl.track(0).unwrap().clone();
    tl.offset(&[0], 6);
    assert!(
        tl.track(0)
            .unwrap()
            .at_phase(0.0)
            .distance(original.sample(6))
            < 1e-9
    );
    tl.offset(&[0], -6);
    tl.translate(&[0], DVec2::new(10.0, -5.0));
    assert!(
        tl.track(0)
            .unwrap()
            .sample(20)
            .distance(original.sample(20) + DVec2::new(10.0, -5.0))
            < 1e-9
    );
    let motion = tl.track(0).unwrap().clone();
    let targets = [DVec2::new(700.0, 100.0), DVec2::new(50.0, 600.0)];
    tl.paste(&[1, 2], &targets, &motion);
    for (k, p) in [1, 2].into_iter().enumerate() {
        let t = tl.track(p).unwrap();
        assert!(t.sample(0).distance(targets[k]) < 1e-9);
        assert!((t.sample(30) - t.sample(0)).distance(motion.sample(30) - motion.sample(0)) < 1e-9);
    }
    assert_eq!(
        tl.master(),
        Some(0),
        "pasted motions are newer than the master"
    );
}

#[test]
fn corrupt_motions_are_refused_whole() {
    let mut tl = with_master(2);
    let good = tl.tracks().to_vec();
    let nan = Track {
        samples: vec![[1.0, 2.0], [f64::NAN, 0.0]],
        offset: 0,
        speed_log2: 0,
        order: 0,
    };
    let empty = Track {
        samples: vec![],
        offset: 0,
        speed_log2: 0,
        order: 1,
    };
    let long = Track {
        samples: vec![[0.0, 0.0]; 40_000],
        offset: 0,
        speed_log2: 0,
        order: 2,
    };
    let huge_order = Track {
        samples: vec![[0.0, 0.0]],
        offset: 0,
        speed_log2: 0,
        order: u64::MAX,
    };
    let fast = Track {
        samples: vec![[0.0, 0.0]],
        offset: 0,
        speed_log2: 9,
        order: 3,
    };
    for bad in [nan, empty, long, huge_order, fast] {
        let msg = tl
            .set_tracks(vec![good[0].clone(), Some(bad)])
            .unwrap_err()
            .to_string();
        assert!(msg.contains("motion"), "{msg}");
        assert_eq!(tl.tracks(), &good[..], "nothing taken from a bad set");
    }
    // Non-finite input while recording is skipped, not stored.
    tl.begin_recording(&[1], &[DVec2::ZERO], RecordMode::Overwrite)
        .unwrap();
    tl.record(0.2, &[DVec2::new(f64::NAN, 0.0)]);
    tl.record(f64::INFINITY, &[DVec2::ZERO]);
    tl.record(0.2, &[DVec2::new(5.0, 5.0)]);
    tl.end_recording().unwrap();
    assert!(tl
        .track(1)
        .unwrap()
        .samples
        .iter()
        .all(|s| s[0].is_finite() && s[1].is_finite()));
}

#[test]
fn the_metronome_runs_free_then_fits_the_loop() {
    use monster_mash::animation::metronome::{beats_per_cycle, next_beat};
    // Free at 120 bpm: a click every 0.5 s, accent every fourth.
    let b = next_beat(0.2, None, 120.0);
    assert!((b.in_s - 0.3).abs() < 1e-9 && b.index == 1 && b.of == 4);
    let b = next_beat(1.9, None, 120.0);
    assert!((b.in_s - 0.1).abs() < 1e-9 && b.index == 0, "{b:?}");
    // Exactly on a beat: the next one, not the same one again.
    let b = next_beat(1.0, None, 120.0);
    assert!((b.in_s - 0.5).abs() < 1e-9 && b.index == 3);
    // A 1.9 s loop at 120 bpm gets 4 beats of 0.475 s, so every loop starts on beat one.
    assert_eq!(beats_per_cycle(1.9, 120.0), 4);
    let b = next_beat(1.9 * 3.0 + 0.4, Some(1.9), 120.0);
    assert!((b.period_s - 0.475).abs() < 1e-9 && b.of == 4);
    assert!((b.in_s - 0.075).abs() < 1e-9 && b.index == 1, "{b:?}");
    let b = next_beat(1.9 * 2.0 - 0.01, Some(1.9), 120.0);
    assert_eq!(b.index, 0, "the loop's start is the accent");
    // A free clock that starts in the future starts on beat one.
    let b = next_beat(-0.03, None, 120.0);
    assert!((b.in_s - 0.03).abs() < 1e-9 && b.index == 0, "{b:?}");
    // Short loops get at least one beat; nonsense input stays finite.
    assert_eq!(beats_per_cycle(0.05, 60.0), 1);
    for b in [
        next_beat(f64::NAN, Some(f64::NAN), f64::INFINITY),
        next_beat(-3.0, Some(0.0), 0.0),
    ] {
        assert!(
            b.in_s.is_finite() && b.in_s > 0.0 && b.period_s > 0.0,
            "{b:?}"
        );
    }
}

#[test]
fn speed_average_and_trajectory_transforms() {
    let mut tl = with_master(3);
    record(&mut tl, &[1], 1.0, 60.0, RecordMode::TimeScaled, |_, t| {
        circle(t, 1.0) + DVec2::new(200.0, 0.0)
    })
    .unwrap();
    let cycle = tl.cycle_s().unwrap();
    // Pin 1 at double speed is, a quarter cycle in, where it used to be half a cycle in.
    let slow = tl.track(1).unwrap().clone();
    tl.rewind();
    tl.change_speed(&[1], 1);
    let mut play = tl.clone();
    play.advance(0.25 * cycle);
    assert!(play.positions()[1].unwrap().distance(slow.at_phase(0.5)) < 1e-6);
    // Halved twice (¼×), it is a quarter through its loop after a whole cycle, and back at the
    // start after four: slowed motions play through over several cycles.
    tl.change_speed(&[1], -3);
    assert_eq!(tl.track(1).unwrap().speed_log2, -2);
    let mut play = tl.clone();
    play.advance(cycle);
    assert!(play.positions()[1].unwrap().distance(slow.at_phase(0.25)) < 1e-6);
    play.advance(3.0 * cycle);
    assert!(play.positions()[1].unwrap().distance(slow.at_phase(0.0)) < 1e-6);
    // Scrubbing keeps the lap: at ¼× in lap 1 of 4, half a cycle on is 3/8 of the loop.
    let mut scrub = tl.clone();
    scrub.rewind();
    scrub.advance(1.2 * cycle);
    scrub.seek(0.5);
    assert!((scrub.time_s() - 1.5 * cycle).abs() < 1e-9);
    assert!(scrub.positions()[1].unwrap().distance(slow.at_phase(0.375)) < 1e-6);
    scrub.seek(f64::NAN);
    assert!((scrub.time_s() - 1.5 * cycle).abs() < 1e-9, "NaN ignored");
    tl.change_speed(&[1], -9);
    assert_eq!(tl.track(1).unwrap().speed_log2, -3, "clamped at 1/8x");

    // Rotating a quarter turn and doubling about the centroid.
    let before = tl.track(0).unwrap().clone();
    tl.rotate_scale(&[0], PI / 2.0, 2.0);
    let after = tl.track(0).unwrap().clone();
    let (c0, c1) = (before.centroid(), after.centroid());
    assert!(c0.distance(c1) < 0.05);
    for i in [0, 17, 40] {
        let d0 = before.sample(i) - c0;
        let d1 = after.sample(i) - c1;
        assert!(
            d1.distance(2.0 * DVec2::new(-d0.y, d0.x)) < 0.05,
            "sample {i}"
        );
    }
    tl.rotate_scale(&[0], f64::NAN, 2.0);
    tl.rotate_scale(&[0], 0.0, 0.0);
    assert_eq!(tl.track(0), Some(&after), "bad transforms are ignored");

    // Averaging: going over the same loop twice, 10 px apart, leaves ¾ of the way to the second.
    let mut tl = with_master(2);
    let len = tl.track(0).unwrap().len() as f64 / SAMPLE_RATE_HZ;
    let lap = |t: f64| DVec2::new(500.0, 500.0 + if t < len { 0.0 } else { 10.0 });
    record(
        &mut tl,
        &[1],
        2.0 * len,
        60.0,
        RecordMode::Average,
        |_, t| lap(t),
    )
    .unwrap();
    let t1 = tl.track(1).unwrap();
    let mid = t1.samples.len() / 2;
    assert!(
        (t1.sample(mid).y - 507.5).abs() < 0.05,
        "{}",
        t1.sample(mid)
    );
}

#[test]
fn changing_speed_carries_on_from_where_the_pin_is() {
    let mut tl = with_master(2);
    record(&mut tl, &[1], 1.0, 60.0, RecordMode::TimeScaled, |_, t| {
        circle(t, 1.0) + DVec2::new(200.0, 0.0)
    })
    .unwrap();
    let cycle = tl.cycle_s().unwrap();
    let step = 2.0 * PI * 50.0 / 61.0; // one sample of the circle, px
    tl.advance(5.3 * cycle);
    for steps in [1, 1, -3, 2] {
        let before = tl.positions()[1].unwrap();
        tl.change_speed(&[1], steps);
        let after = tl.positions()[1].unwrap();
        assert!(
            before.distance(after) < 0.6 * step,
            "speed {steps}: jumped {:.1} px",
            before.distance(after)
        );
        tl.advance(0.37 * cycle);
    }
}

#[test]
fn a_phase_recording_wraps_round_the_cycle_and_records_several_pins() {
    let mut tl = with_master(3);
    let len = tl.track(0).unwrap().len();
    let cycle = tl.cycle_s().unwrap();
    tl.advance(0.8 * cycle);
    let start = tl.phase() * len as f64;
    // Two pins at once, for 0.5 s: the take runs past the last slot into the first ones.
    let line = |p: usize, t: f64| DVec2::new(100.0 + 100.0 * p as f64 + 60.0 * t, 50.0 * p as f64);
    record(&mut tl, &[1, 2], 0.5, 60.0, RecordMode::Overwrite, line).unwrap();
    for p in [1, 2] {
        let t = tl.track(p).unwrap();
        assert_eq!(t.len(), len);
        // Slots 5..15 are after the wrap: 0.5 s of take covers 0.8·len..len and 0..~10.
        for slot in 5..15 {
            let since = (slot as f64 + len as f64 - start) / SAMPLE_RATE_HZ;
            // Clear of the smoothing where the take ends (±5 samples of 0.5 s).
            if !(0.1..0.35).contains(&since) {
                continue;
            }
            assert!(
                t.sample(slot).distance(line(p, since)) < 1e-6 + 0.01,
                "pin {p} slot {slot}: {}",
                t.sample(slot)
            );
        }
    }
}

#[test]
fn a_first_take_can_start_on_the_metronome_beat() {
    // A two-second circle whose nearest beat came 0.1 s after the take started.
    for beat in [0.1, -0.1, 0.0] {
        let mut tl = Timeline::new(1);
        let at = |t: f64| circle(t, 2.0);
        tl.begin_recording(&[0], &[at(0.0)], RecordMode::Overwrite)
            .unwrap();
        for k in 1..=120 {
            tl.record(1.0 / 60.0, &[at(k as f64 / 60.0)]);
        }
        tl.end_recording_on_beat(Some(beat)).unwrap();
        let t = tl.track(0).unwrap();
        // Sample 0 (the loop's start, beat one) is the pose at the beat. (The loop is 121
        // samples long, so 0.1 s before its start is 121/60 − 0.1 s into it.)
        let expected = at(beat.rem_euclid(121.0 / 60.0));
        // Within the seam smoothing (about 1 px here); a sample off would be 2.6 px.
        assert!(
            t.sample(0).distance(expected) < 1.2,
            "beat {beat}: {} vs {expected}",
            t.sample(0)
        );
        // Playback carries on from the release: where the take ended (= where it started).
        let p = tl.positions()[0].unwrap();
        assert!(p.distance(at(2.0)) < 3.0, "beat {beat}: plays from {p}");
        assert!((tl.time_s() - (-beat).rem_euclid(121.0 / 60.0)).abs() < 1.0 / 60.0);
    }
    // A later take (a master exists, not re-recorded) is phase-aligned and not turned.
    let mut tl = with_master(2);
    let before = tl.track(0).unwrap().clone();
    tl.begin_recording(&[1], &[DVec2::ZERO], RecordMode::TimeScaled)
        .unwrap();
    tl.record(0.5, &[DVec2::new(10.0, 0.0)]);
    let clock = tl.time_s();
    tl.end_recording_on_beat(Some(0.2)).unwrap();
    assert_eq!(tl.track(0), Some(&before));
    assert!(
        (tl.time_s() - clock).abs() < 1e-9,
        "the clock is left alone"
    );
}
