//! The version-neutral core: the model trait and its variable table, the instance with its state
//! machine and value dispatch, the call-state table of every function of both versions, FMU
//! states, the clock, the registry of live instances, logging, the GUID, the shared parts of the
//! model descriptions, and the one C call boundary. It imports nothing of [`crate::fmi2`] or
//! [`crate::fmi3`]; below it sit only both versions' C types ([`crate::ffi`]).

pub mod boundary;
pub mod clock;
pub mod description;
pub mod functions;
pub mod guid;
pub mod instance;
pub mod jacobian;
pub mod logging;
pub mod machine;
pub mod model;
pub mod outcome;
pub mod registry;
pub mod rules;
pub mod state;
pub mod structure;
pub(crate) mod text;
pub mod uri;
pub mod variables;
