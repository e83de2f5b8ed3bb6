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
    /// The selected parts copied flipped about their vertical axis, beside them.
    MirrorDuplicate,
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
    Background,
    RemoveBackground,
    Texture,
    Shading,
    Template,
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
    /// Posing with full 3D rotations or rotations about the view axis (the project's setting).
    Rotations,
    /// A key pose for the selected pins at the loop's current time.
    AddKey,
    /// Recorded motion to keys and back.
    KeysOrMotion,
    /// The selected pins ride on the last selected one.
    ParentPins,
    /// A layer key from now: the selected pin's part passes in front of the part over it.
    LayerKeyFront,
    /// A layer key from now: the selected pin's part passes behind the part under it.
    LayerKeyBehind,
    /// A layer key from now, in front if it can, else behind (the toolbar's Swap depth).
    LayerKeySwap,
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
    (Command::MirrorDuplicate, "mirrorDuplicate"),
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
    (Command::Background, "background"),
    (Command::RemoveBackground, "removeBackground"),
    (Command::Texture, "texture"),
    (Command::Shading, "shading"),
    (Command::Template, "template"),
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
    (Command::Rotations, "rotations"),
    (Command::AddKey, "addKey"),
    (Command::KeysOrMotion, "keysOrMotion"),
    (Command::ParentPins, "parentPins"),
    (Command::LayerKeyFront, "layerKeyFront"),
    (Command::LayerKeyBehind, "layerKeyBehind"),
    (Command::LayerKeySwap, "layerKeySwap"),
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
