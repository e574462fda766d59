//! One file per command: `run` resolves its arguments, calls the library
//! and hands the report to a sink.

pub mod batch;
pub mod envelope;
pub mod land;
pub mod merge;
pub mod pareto;
pub mod plot;
pub mod sensitivity;
pub mod sweep;
pub mod table;
pub mod validate;
