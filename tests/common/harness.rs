//! The page and both workers played in one thread, for the tests that drive the editor as a
//! user does (`tests/editor.rs`, `tests/posing.rs`): it builds each sketch the editor sends with
//! the rotations the build asks for, settles it, binds the pins the editor sends, solves, and
//! feeds the results back as the workers' messages. Positions: pointer input in screen px
//! (`*_screen`) or canvas px (the rest), the model in canvas px.
#![allow(dead_code)]

use crate::common::QUADRUPED;
use glam::DVec2;
use monster_mash::clock::NoClock;
use monster_mash::editor::input::PointerSample;
use monster_mash::editor::{
    BuiltModel, Button, Command, Editor, Effect, Input, Mode, Modifiers, PointerDown, PointerKind,
    Start, Tone,
};
use monster_mash::mesh::Model;
use monster_mash::reconstruct::{reconstruct, ReconstructParams};
use monster_mash::sketch::format;
use monster_mash::solver::layer_order::LayerOrder;
use monster_mash::solver::pin_set::{PinSet, PinsMessage};
use monster_mash::solver::{ArapL, Budget, SolverParams};

/// The page and both workers, in one thread.
pub struct Harness {
    pub editor: Editor,
    pub now: f64,
    pub density: f64,
    /// The built model: its settled rest, the solver and the pins bound on it.
    pub solver: Option<(u64, Model, ArapL, PinSet)>,
    pub messages: Vec<(String, Tone)>,
    pub status: String,
    pub autosaves: usize,
    /// The rotations each build asked for (true: full), in order.
    pub builds: Vec<bool>,
    pub last_pins: Option<PinsMessage>,
    pub lost: Vec<u64>,
    pub downloads: Vec<String>,
    /// Share links made (fragments) and how often the host was told to draw the image.
    pub shares: Vec<String>,
    pub images_shown: usize,
    pub fresh_projects: usize,
    /// Inputs to feed back (worker results), in order.
    pub queue: Vec<Input>,
    /// Breathing factors sent to worker xy, in order.
    pub breaths: Vec<Vec<f64>>,
    /// Depth orders sent to worker z (layer keys), in order.
    pub layer_orders: Vec<Vec<f64>>,
}

pub const SCREEN: DVec2 = DVec2::new(1200.0, 900.0);

impl Harness {
    pub fn new(start: Start) -> Self {
        let mut h = Harness {
            editor: Editor::new(start),
            now: 1000.0,
            density: 20.0,
            solver: None,
            messages: Vec::new(),
            status: String::new(),
            autosaves: 0,
            builds: Vec::new(),
            last_pins: None,
            lost: Vec::new(),
            downloads: Vec::new(),
            shares: Vec::new(),
            images_shown: 0,
            fresh_projects: 0,
            queue: Vec::new(),
            breaths: Vec::new(),
            layer_orders: Vec::new(),
        };
        h.input(Input::Resize { size: SCREEN });
        h
    }

    pub fn empty() -> Self {
        Self::new(Start::Empty)
    }

    pub fn input(&mut self, i: Input) {
        let effects = self.editor.handle(i, self.now);
        self.run(effects);
        while !self.queue.is_empty() {
            let q = std::mem::take(&mut self.queue);
            for i in q {
                let effects = self.editor.handle(i, self.now);
                self.run(effects);
            }
        }
    }

    pub fn run(&mut self, effects: Vec<Effect>) {
        for e in effects {
            match e {
                Effect::Build {
                    generation,
                    sketch,
                    full_rotations,
                } => self.build(generation, &sketch, full_rotations),
                Effect::ClearModel => self.solver = None,
                Effect::Pins { generation, pins } => {
                    let msg: PinsMessage = serde_json::from_str(&pins).expect("pins message");
                    self.last_pins = Some(msg.clone());
                    self.set_pins(generation, &msg);
                }
                Effect::ResetPose => {}
                Effect::PartScales { generation, scales } => {
                    if let Some((g, _, solver, _)) = &mut self.solver {
                        if *g == generation {
                            solver.set_part_scales(&scales);
                        }
                    }
                    self.breaths.push(scales);
                }
                Effect::LayerOrder { generation, pairs } => {
                    if let Some((g, _, solver, _)) = &mut self.solver {
                        if *g == generation {
                            let parts = solver.rest.model.parts.len();
                            solver.set_layer_order(LayerOrder::from_flat(&pairs, parts));
                        }
                    }
                    self.layer_orders.push(pairs);
                }
                Effect::Message { text, tone, .. } => self.messages.push((text, tone)),
                Effect::Status { text } => self.status = text,
                Effect::Autosave { fresh } => {
                    self.autosaves += 1;
                    self.fresh_projects += usize::from(fresh);
                }
                Effect::Share { fragment, .. } => self.shares.push(fragment),
                Effect::TracingImage => self.images_shown += 1,
                Effect::Download { text, .. } => self.downloads.push(text),
                // Timers go off at once: the editor checks their time itself.
                Effect::Wake { .. } => self.queue.push(Input::Wake),
                _ => {}
            }
        }
    }

    /// Worker xy builds and worker z settles, with the rotations the build asks for; the page is
    /// told both.
    pub fn build(&mut self, generation: u64, sketch: &str, full_rotations: bool) {
        self.builds.push(full_rotations);
        let built = format::parse(sketch)
            .map_err(|e| e.to_string())
            .and_then(|s| {
                reconstruct(&s, &ReconstructParams::with_density(self.density), &NoClock)
                    .map_err(|e| e.to_string())
            });
        let rec = match built {
            Ok(r) => r,
            Err(message) => {
                self.queue.push(Input::BuildFailed {
                    generation,
                    message,
                });
                return;
            }
        };
        let warnings = rec.warnings.iter().map(|w| w.message.clone()).collect();
        let built = BuiltModel::from_model(generation, &rec.model, warnings);
        let params = SolverParams {
            full_rotations,
            ..SolverParams::default()
        };
        let mut solver = ArapL::new(rec.model, params).expect("solver");
        solver.settle(60, 0.01, &NoClock).expect("settles");
        let settled = solver.posed_model();
        let z: Vec<f32> = solver.z.z.iter().map(|&z| z as f32).collect();
        self.solver = Some((generation, settled.clone(), solver, PinSet::new(settled)));
        self.queue.push(Input::ModelBuilt(built));
        self.queue.push(Input::Z { generation, z });
    }

    pub fn set_pins(&mut self, generation: u64, msg: &PinsMessage) {
        let Some((g, _, solver, pins)) = self.solver.as_mut() else {
            return;
        };
        if *g != generation {
            return;
        }
        let t = pins.targets(msg);
        let targets: Vec<_> = t.targets.iter().map(|&(v, xy)| (v, xy, None)).collect();
        solver.set_pins(&targets).expect("pins set");
        if !t.lost.is_empty() {
            self.lost = t.lost.clone();
            self.queue.push(Input::PinsLost {
                generation,
                ids: t.lost,
            });
        }
    }

    /// `n` solver frames, their positions sent to the page.
    pub fn solve(&mut self, n: usize) {
        let Some((g, _, solver, _)) = self.solver.as_mut() else {
            return;
        };
        for _ in 0..n {
            solver
                .step(
                    Budget {
                        ms: f64::INFINITY,
                        iterations: Some(8),
                    },
                    &NoClock,
                )
                .expect("step");
        }
        let g = *g;
        let xy: Vec<f32> = solver
            .xy
            .xy
            .iter()
            .flat_map(|p| [p.x as f32, p.y as f32])
            .collect();
        let z: Vec<f32> = solver.z.z.iter().map(|&z| z as f32).collect();
        self.input(Input::Xy { generation: g, xy });
        self.input(Input::Z { generation: g, z });
    }

    pub fn screen(&self, p: DVec2) -> DVec2 {
        self.editor.view().screen_from_canvas(p)
    }

    pub fn down(&mut self, id: i32, p: DVec2, button: Button, modifiers: Modifiers) {
        let at = self.screen(p);
        self.input(Input::PointerDown(PointerDown {
            id,
            at,
            button,
            kind: PointerKind::Mouse,
            pressure: 0.5,
            modifiers,
        }));
    }

    pub fn move_to(&mut self, id: i32, p: DVec2) {
        let at = self.screen(p);
        self.input(Input::PointerMove {
            id,
            samples: vec![PointerSample { at, pressure: 0.5 }],
        });
    }

    pub fn up(&mut self, id: i32) {
        self.input(Input::PointerUp { id });
    }

    /// A press of pointer 7 at a screen point.
    pub fn down_screen(&mut self, at: DVec2) {
        self.input(Input::PointerDown(PointerDown {
            id: 7,
            at,
            button: Button::Primary,
            kind: PointerKind::Mouse,
            pressure: 0.5,
            modifiers: Modifiers::default(),
        }));
    }

    /// Pointer 7 moved to a screen point.
    pub fn move_screen(&mut self, at: DVec2) {
        self.input(Input::PointerMove {
            id: 7,
            samples: vec![PointerSample { at, pressure: 0.5 }],
        });
    }

    /// Drags pointer 7 from `from` to `to` (screen px) in `steps` moves, with a frame and
    /// four solver frames before each move, and long enough after it for no double-click.
    pub fn drag_screen(&mut self, from: DVec2, to: DVec2, steps: usize) {
        self.down_screen(from);
        for k in 1..=steps {
            self.frames(16.0);
            self.move_screen(from.lerp(to, k as f64 / steps as f64));
            self.solve(4);
        }
        self.up(7);
        self.now += 500.0;
    }

    /// A mouse stroke through `points` (canvas px), 8 ms between samples.
    pub fn draw_with(&mut self, points: &[DVec2], button: Button, modifiers: Modifiers) {
        self.down(1, points[0], button, modifiers);
        for &p in &points[1..] {
            self.now += 8.0;
            self.move_to(1, p);
        }
        self.up(1);
        self.now += 20.0;
    }

    pub fn draw(&mut self, points: &[DVec2]) {
        self.draw_with(points, Button::Primary, Modifiers::default());
    }

    /// A click, and long enough after it that the next is not a double-click.
    pub fn tap_with(&mut self, p: DVec2, button: Button, modifiers: Modifiers) {
        self.down(1, p, button, modifiers);
        self.up(1);
        self.now += 500.0;
    }

    pub fn tap(&mut self, p: DVec2) {
        self.tap_with(p, Button::Primary, Modifiers::default());
    }

    pub fn double_tap(&mut self, p: DVec2) {
        self.down(1, p, Button::Primary, Modifiers::default());
        self.up(1);
        self.now += 120.0;
        self.down(1, p, Button::Primary, Modifiers::default());
        self.up(1);
        self.now += 500.0;
    }

    pub fn key(&mut self, key: &str) {
        self.key_with(key, Modifiers::default());
    }

    pub fn key_with(&mut self, key: &str, modifiers: Modifiers) {
        self.input(Input::KeyDown {
            key: key.into(),
            modifiers,
            repeat: false,
        });
        self.input(Input::KeyUp { key: key.into() });
    }

    pub fn ctrl(&mut self, key: &str) {
        self.key_with(
            key,
            Modifiers {
                ctrl: true,
                ..Default::default()
            },
        );
    }

    pub fn command(&mut self, c: Command) {
        self.input(Input::Command(c));
    }

    pub fn undo(&mut self) {
        self.ctrl("z");
    }

    pub fn redo(&mut self) {
        self.ctrl("y");
    }

    /// Frames for `ms` of host time at 60 Hz.
    pub fn frames(&mut self, ms: f64) {
        let end = self.now + ms;
        while self.now < end {
            self.now += 1000.0 / 60.0;
            self.input(Input::Frame);
        }
    }

    /// Drags a pin from `from` to `to` in `steps` moves, a frame between moves.
    pub fn drag(&mut self, from: DVec2, to: DVec2, steps: usize) {
        self.down(7, from, Button::Primary, Modifiers::default());
        for k in 1..=steps {
            self.frames(16.0);
            self.move_to(7, from.lerp(to, k as f64 / steps as f64));
        }
        self.frames(16.0);
        self.up(7);
    }

    pub fn json(&self) -> String {
        self.editor.document_json()
    }

    pub fn part_names(&self) -> Vec<String> {
        self.editor
            .document()
            .parts()
            .iter()
            .map(|p| p.name.clone())
            .collect()
    }

    pub fn last_message(&self) -> &str {
        self.messages.last().map_or("", |(m, _)| m.as_str())
    }

    pub fn open(&mut self, name: &str, text: &str) {
        self.input(Input::Open {
            name: name.into(),
            bytes: text.as_bytes().to_vec(),
        });
    }

    /// Opens the quadruped (no pins), goes to animate mode and lets the view turn.
    pub fn quadruped_animate(&mut self) {
        let mut s = format::parse(QUADRUPED).unwrap();
        s.pins.clear();
        self.open("q.json", &format::to_json(&s));
        self.key("3");
        assert_eq!(self.editor.mode(), Mode::Animate);
        assert!(self.editor.model().is_some_and(|m| m.settled));
        self.frames(600.0);
    }

    /// The face the xy worker bound pin `i` to, and its part name.
    pub fn bound_part(&mut self, i: usize) -> Option<String> {
        let msg = self.last_pins.clone()?;
        let (_, model, _, pins) = self.solver.as_mut()?;
        let one = PinsMessage {
            pins: vec![msg.pins.get(i)?.clone()],
            pulls: vec![],
        };
        let t = pins.targets(&one);
        let v = t.targets.first()?.0;
        Some(
            model.parts[model.vertex_part[v as usize] as usize]
                .name
                .clone(),
        )
    }
}
