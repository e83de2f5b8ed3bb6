//! Everything a key, button or menu can ask for, by the name the page's toolbar uses.

/// A command. Names (see [`Command::name`]) are the page's `data-command` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Command {
    Draw,
    Inflate,
    Animate,
    Redraw,
    Undo,
    Redo,
    Delete,
    SelectAll,
    Deselect,
    Duplicate,
    LayerUp,
    LayerDown,
    LayerFront,
    LayerBack,
    Behind,
    BackPins,
    Rotate,
    ResetPose,
    NewProject,
    Fit,
    ResetView,
    Open,
    Save,
    SaveSketch,
    Share,
    Export,
    EditCopy,
    Projects,
    Image,
    Help,
    Record,
    Play,
    PinsVisible,
    RecordMode,
    OffsetLater,
    OffsetEarlier,
    Faster,
    Slower,
    TurnLeft,
    TurnRight,
    Shrink,
    Grow,
    Metronome,
    CopyMotion,
    PasteMotion,
}

const NAMES: &[(Command, &str)] = &[
    (Command::Draw, "draw"),
    (Command::Inflate, "inflate"),
    (Command::Animate, "animate"),
    (Command::Redraw, "redraw"),
    (Command::Undo, "undo"),
    (Command::Redo, "redo"),
    (Command::Delete, "delete"),
    (Command::SelectAll, "selectAll"),
    (Command::Deselect, "deselect"),
    (Command::Duplicate, "duplicate"),
    (Command::LayerUp, "layerUp"),
    (Command::LayerDown, "layerDown"),
    (Command::LayerFront, "layerFront"),
    (Command::LayerBack, "layerBack"),
    (Command::Behind, "behind"),
    (Command::BackPins, "backPins"),
    (Command::Rotate, "rotate"),
    (Command::ResetPose, "resetPose"),
    (Command::NewProject, "newProject"),
    (Command::Fit, "fit"),
    (Command::ResetView, "resetView"),
    (Command::Open, "open"),
    (Command::Save, "save"),
    (Command::SaveSketch, "saveSketch"),
    (Command::Share, "share"),
    (Command::Export, "export"),
    (Command::EditCopy, "editCopy"),
    (Command::Projects, "projects"),
    (Command::Image, "image"),
    (Command::Help, "help"),
    (Command::Record, "record"),
    (Command::Play, "play"),
    (Command::PinsVisible, "pinsVisible"),
    (Command::RecordMode, "recordMode"),
    (Command::OffsetLater, "offsetLater"),
    (Command::OffsetEarlier, "offsetEarlier"),
    (Command::Faster, "faster"),
    (Command::Slower, "slower"),
    (Command::TurnLeft, "turnLeft"),
    (Command::TurnRight, "turnRight"),
    (Command::Shrink, "shrink"),
    (Command::Grow, "grow"),
    (Command::Metronome, "metronome"),
    (Command::CopyMotion, "copyMotion"),
    (Command::PasteMotion, "pasteMotion"),
];

impl Command {
    pub fn name(self) -> &'static str {
        NAMES
            .iter()
            .find(|(c, _)| *c == self)
            .map_or("", |(_, n)| n)
    }

    pub fn from_name(name: &str) -> Option<Command> {
        NAMES.iter().find(|(_, n)| *n == name).map(|(c, _)| *c)
    }
}
