//! touchdown: rocket boosters landing on legs.
//!
//! The pipeline, one module each:
//! static description ([`description`]: vehicle, scenario) -> model
//! ([`model`]: 1-DOF reference, stepping a state under a [`damper`] law) ->
//! samples ([`trace`]) -> figures ([`metrics`], [`study`]) -> sinks
//! ([`sink`]: terminal tables, JSON, CSV, Rerun). [`campaign`] lands many
//! dispersed landings in parallel and summarises them.
//!
//! The arrows run one way. On the ground floor, [`error`], [`field`] (the
//! descriptor of every numeric input: name, unit, range) and [`units`];
//! above them the [`damper`] laws; then the descriptions, which hold laws'
//! settings; then the models, which read descriptions; then campaigns,
//! studies, reports and sinks; the CLI on top.

pub mod campaign;
pub mod cli;
pub mod damper;
pub mod description;
pub mod error;
pub mod field;
pub mod memory;
pub mod metrics;
pub mod model;
pub mod report;
pub mod rows;
pub mod sink;
pub mod study;
pub mod trace;
pub mod units;
