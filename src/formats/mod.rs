//! Files other tools read: OBJ and binary glTF, in canvas or export space.

pub mod glb;
pub mod obj;
pub mod space;
