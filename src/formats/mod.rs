//! Files: OBJ and binary glTF for other tools (canvas or export space; the baked loop as an
//! animated GLB or an OBJ sequence), and the project the app edits — its file, its share links,
//! and the reference app's projects it imports.

pub mod animated_glb;
pub mod bounded_inflate;
pub mod glb;
pub mod morph_basis;
pub mod obj;
pub mod palette;
pub mod plain_text;
pub mod project;
pub mod reference_project;
pub mod region_trace;
pub mod share_link;
pub mod space;
pub mod texture;
pub mod zip_archive;
