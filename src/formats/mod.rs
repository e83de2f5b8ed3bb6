//! Files: OBJ and binary glTF for other tools (canvas or export space), and the project the app
//! edits.

pub mod glb;
pub mod obj;
pub mod project;
pub mod space;
