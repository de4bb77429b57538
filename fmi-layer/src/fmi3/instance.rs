//! What an FMI 3.0 handle points to: the core instance and the model's table seen as FMI 3.0
//! variables, made once per instance.

use std::ffi::CString;
use std::ops::{Deref, DerefMut};
use std::path::PathBuf;

use super::values::Table;
use crate::common::boundary::Hosted;
use crate::common::instance::Instance;
use crate::common::logging::{Callback, Logger};
use crate::common::machine::{Api, Interface};
use crate::common::model::Model;
use crate::ffi::{fmi3InstanceEnvironment, fmi3LogMessageCallback};

/// An FMI 3.0 instance: the core first (`#[repr(C)]`, so the handle's address is the core's,
/// whose model type the registry reads), then the FMI 3.0 view of the table.
#[repr(C)]
pub struct Fmi3Instance<M: Model> {
    core: Instance<M>,
    table: Table<M>,
}

impl<M: Model> Fmi3Instance<M> {
    /// A fresh instance for `interface` logging to `log_message`; Err if the table has no FMI 3.0
    /// view ([`super::view::variables`]).
    pub fn new(
        interface: Interface,
        instance_name: CString,
        log_message: fmi3LogMessageCallback,
        env: fmi3InstanceEnvironment,
        logging_on: bool,
        resource_dir: Option<PathBuf>,
    ) -> Result<Self, String> {
        let logger = Logger::new(Callback::Fmi3(log_message), env, instance_name, logging_on);
        let table = Table::new()?;
        Ok(Fmi3Instance { core: Instance::with_logger(interface, Api::Fmi3, logger, resource_dir), table })
    }

    /// The core instance and the table, apart.
    pub fn split(&mut self) -> (&mut Instance<M>, &Table<M>) {
        (&mut self.core, &self.table)
    }
}

impl<M: Model> Hosted for Fmi3Instance<M> {
    type Model = M;
    const API: Api = Api::Fmi3;
    #[inline(always)]
    fn core(&mut self) -> &mut Instance<M> {
        &mut self.core
    }
}

impl<M: Model> Deref for Fmi3Instance<M> {
    type Target = Instance<M>;
    fn deref(&self) -> &Instance<M> {
        &self.core
    }
}

impl<M: Model> DerefMut for Fmi3Instance<M> {
    fn deref_mut(&mut self) -> &mut Instance<M> {
        &mut self.core
    }
}
