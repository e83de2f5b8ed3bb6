//! Files: OBJ and binary glTF for other tools (canvas or export space; the baked loop as an
//! animated GLB or an OBJ sequence), and the project the app edits.

pub mod animated_glb;
pub mod glb;
pub mod morph_basis;
pub mod obj;
pub mod palette;
pub mod project;
pub mod space;
