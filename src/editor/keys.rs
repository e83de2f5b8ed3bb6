//! The key table: one list drives the keyboard handling and the shortcut sheet (`?`), so the sheet
//! can never promise a key that does nothing.

use super::command::Command;
use super::input::Modifiers;
use serde::Serialize;

/// One shortcut as the sheet shows it.
#[derive(Debug, Clone, Serialize)]
pub struct Shortcut {
    /// Each chord as one key cap, e.g. `["Ctrl+Shift+Z", "Ctrl+Y"]`.
    pub keys: Vec<&'static str>,
    /// Other ways to do the same thing, in words (shown after the keys, not as a key cap).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub also: Option<&'static str>,
    pub what: &'static str,
    #[serde(skip)]
    pub command: Command,
    #[serde(skip)]
    matches: fn(&str, Modifiers) -> bool,
}

fn plain(key: &str, m: Modifiers, want: &str) -> bool {
    !m.ctrl && key.eq_ignore_ascii_case(want)
}

macro_rules! key {
    ($keys:expr, $also:expr, $what:expr, $cmd:ident, $f:expr) => {
        Shortcut {
            keys: $keys.to_vec(),
            also: $also,
            what: $what,
            command: Command::$cmd,
            matches: $f,
        }
    };
}

/// Every shortcut, in the order the sheet lists them.
pub fn shortcuts() -> Vec<Shortcut> {
    vec![
        key!(["1"], None, "Draw mode", Draw, |k, m| plain(k, m, "1")),
        key!(["2"], None, "Inflate mode", Inflate, |k, m| plain(k, m, "2")),
        key!(["3"], None, "Animate mode", Animate, |k, m| plain(k, m, "3")),
        key!(["4"], None, "Redraw the selected part (keeps its depth)", Redraw, |k, m| plain(k, m, "4")),
        key!(["Ctrl+Z"], None, "Undo", Undo, |k, m| m.ctrl && !m.shift && k.eq_ignore_ascii_case("z")),
        key!(["Ctrl+Shift+Z", "Ctrl+Y"], None, "Redo", Redo, |k, m| m.ctrl
            && ((m.shift && k.eq_ignore_ascii_case("z")) || k.eq_ignore_ascii_case("y"))),
        key!(["Delete", "Backspace"], None, "Delete the selected parts (the last drawn if none is selected), pins, or the selected pins' motions", Delete, |k, _| k == "Delete" || k == "Backspace"),
        key!(["Ctrl+A"], None, "Select all", SelectAll, |k, m| m.ctrl && k.eq_ignore_ascii_case("a")),
        key!(["Esc"], None, "Cancel the stroke, deselect", Deselect, |k, _| k == "Escape"),
        key!(["D"], Some("or double-click a part; again removes the copy"), "Duplicate the selected parts behind everything", Duplicate, |k, m| !m.shift && plain(k, m, "d")),
        key!(["Shift+D"], None, "Mirrored duplicate: the selected parts flipped left to right, beside them", MirrorDuplicate, |k, m| m.shift && plain(k, m, "d")),
        key!(["Shift+PgUp"], Some("or Swap depth in the toolbar; the span shows on the loop bar (drag its ends, double-click to delete)"), "Animate: from now the selected pin's part passes in front of the part over it", LayerKeyFront, |k, m| m.shift && k == "PageUp"),
        key!(["Shift+PgDn"], None, "Animate: from now the selected pin's part passes behind the part under it", LayerKeyBehind, |k, m| m.shift && k == "PageDown"),
        key!(["PgUp"], None, "Move the selected parts one layer nearer (Animate: shift the motion ⅛ loop ahead)", LayerUp, |k, _| k == "PageUp"),
        key!(["PgDn"], None, "Move the selected parts one layer farther (Animate: shift the motion ⅛ loop back)", LayerDown, |k, _| k == "PageDown"),
        key!(["Home"], None, "Move the selected parts to the front (Animate: back to the loop's start)", LayerFront, |k, _| k == "Home"),
        key!(["End"], None, "Move the selected parts to the back", LayerBack, |k, _| k == "End"),
        key!(["B"], Some("or hold Alt, or draw with the right button"), "Draw behind", Behind, |k, m| plain(k, m, "b")),
        key!(["U"], Some("or hold Alt, or press with the right button"), "Pins on the back surface (underside)", BackPins, |k, m| plain(k, m, "u")),
        key!(["V"], Some("or drag with the middle button; hold Space and drag to pan"), "Drag to turn the view (Inflate, Animate) or to pan it (Draw)", Rotate, |k, m| plain(k, m, "v")),
        key!(["R"], None, "Reset the pose", ResetPose, |k, m| plain(k, m, "r")),
        key!(["F"], None, "Fit the drawing area to the window", Fit, |k, m| plain(k, m, "f")),
        key!(["0"], None, "Reset the view", ResetView, |k, m| plain(k, m, "0")),
        key!(["E"], None, "Record: the next pin drag records its motion (Animate)", Record, |k, m| plain(k, m, "e")),
        key!(["Space"], None, "Play or pause the motions", Play, |_, _| false),
        key!(["Shift+K"], None, "Turn the selected pins' recorded motion into keys, or their keys into a motion", KeysOrMotion, |k, m| m.shift && plain(k, m, "k")),
        key!(["K"], Some("then drag the pin; keys show on the loop bar (drag them, double-click to delete)"), "Key the selected pins where they are, at this time of the loop", AddKey, |k, m| !m.shift && plain(k, m, "k")),
        key!(["P"], None, "The selected pins ride on the last selected pin's motion (one pin: it stops riding)", ParentPins, |k, m| plain(k, m, "p")),
        key!(["T"], None, "Recording mode: overwrite, average, time-scaled", RecordMode, |k, m| plain(k, m, "t")),
        key!(["M"], None, "Metronome on or off (tempo in the toolbar)", Metronome, |k, m| plain(k, m, "m")),
        key!(["]"], None, "The selected pins' motion twice as fast", Faster, |k, m| plain(k, m, "]")),
        key!(["["], None, "The selected pins' motion half as fast", Slower, |k, m| plain(k, m, "[")),
        key!([","], None, "Turn the selected trajectories 15° anticlockwise", TurnLeft, |k, m| plain(k, m, ",")),
        key!(["."], None, "Turn the selected trajectories 15° clockwise", TurnRight, |k, m| plain(k, m, ".")),
        key!(["<"], None, "Shrink the selected trajectories", Shrink, |k, m| plain(k, m, "<")),
        key!([">"], None, "Grow the selected trajectories", Grow, |k, m| plain(k, m, ">")),
        key!(["H"], None, "Show or hide pins and trajectories", PinsVisible, |k, m| plain(k, m, "h")),
        key!(["X"], None, "Texture the model with the tracing image (x-ray projection) or not", Texture, |k, m| plain(k, m, "x")),
        key!(["L"], None, "Shading (lighting) of the model on or off", Shading, |k, m| plain(k, m, "l")),
        key!(["O"], None, "Out-of-plane posing: full 3D rotations, or rotations in the image plane (the project's setting)", Rotations, |k, m| plain(k, m, "o")),
        key!(["J"], None, "Show or hide the tracing image while drawing", Template, |k, m| plain(k, m, "j")),
        key!(["+"], None, "Shift the selected pins' motion one sample ahead", OffsetLater, |k, m| !m.ctrl && (k == "+" || k == "=")),
        key!(["-"], None, "Shift the selected pins' motion one sample back", OffsetEarlier, |k, m| !m.ctrl && (k == "-" || k == "_")),
        key!(["Ctrl+C"], None, "Copy the selected pin's motion", CopyMotion, |k, m| m.ctrl && k.eq_ignore_ascii_case("c")),
        key!(["Ctrl+V"], None, "Give the selected pins the copied motion", PasteMotion, |k, m| m.ctrl && k.eq_ignore_ascii_case("v")),
        key!(["N"], None, "Start over (undoable)", NewProject, |k, m| plain(k, m, "n")),
        key!(["Ctrl+O"], None, "Open a project, a sketch or a Monster Mash .zip", Open, |k, m| m.ctrl && !m.shift && k.eq_ignore_ascii_case("o")),
        key!(["Ctrl+Shift+O"], None, "Your projects (kept in this browser)", Projects, |k, m| m.ctrl && m.shift && k.eq_ignore_ascii_case("o")),
        key!(["Ctrl+S"], None, "Save the project (.mmproj, with its image and settings)", Save, |k, m| m.ctrl && !m.shift && k.eq_ignore_ascii_case("s")),
        key!(["Ctrl+Shift+S"], None, "Save the sketch alone (.json interchange format)", SaveSketch, |k, m| m.ctrl && m.shift && k.eq_ignore_ascii_case("s")),
        key!(["Ctrl+Shift+L"], None, "Copy a link that plays the animation", Share, |k, m| m.ctrl && m.shift && k.eq_ignore_ascii_case("l")),
        key!(["Ctrl+E"], None, "Export: animated glTF, OBJ, PNG, video or GIF", Export, |k, m| m.ctrl && !m.shift && k.eq_ignore_ascii_case("e")),
        key!(["?"], None, "Show or hide this sheet", Help, |k, _| k == "?"),
    ]
}

/// The command a key press asks for, if any. Space is not here: a tap plays or pauses, a hold
/// with a drag pans, which only the editor can tell apart (on release).
pub fn command_for(key: &str, modifiers: Modifiers) -> Option<Command> {
    shortcuts()
        .into_iter()
        .find(|s| (s.matches)(key, modifiers))
        .map(|s| s.command)
}
