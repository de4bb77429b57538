//! The packaged FMUs under other masters: the C programs of `fmu-build/tests/c` (natively and under Wine)
//! and the `fmi` crate (FMI 2.0 and 3.0); one test binary, a module per master.

#[path = "../common/mod.rs"]
mod common;

mod c_client;
mod c_foreign_instances;
mod c_model_exchange;
mod c_replay;
mod fmi_crate_fmi3;
mod fmi_crate_master;
mod fmi_crate_model_exchange;
