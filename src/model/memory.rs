//! The memory a landing's samples take, checked before it runs.
//!
//! A landing keeps every sample: its figures, its recording and its tables
//! are made from them at the end. One that would not fit in the memory the
//! machine has free is refused before it starts, saying how much it needs,
//! rather than left to the kernel's out-of-memory killer an hour in.

use crate::error::Error;

/// What a `land` holds at its peak over its samples' own bytes, with a
/// recording and a `--csv` table built from them (measured as peak resident
/// memory: 3D at `--duration 120`, 2.5 kB a landing's sample for 736 B of
/// frame; 1-DOF at `--duration 1200`, 300 B for 48 B of sample, most of it
/// the recording's columns).
pub const OVERHEAD_3D: f64 = 3.5;
pub const OVERHEAD_1DOF: f64 = 6.5;

/// Refuse a run of `samples` samples of `bytes_per_sample` each (times
/// `overhead`) when it would not fit in the memory available now (where the
/// system says, through sysinfo; elsewhere nothing is refused).
pub fn check_fits(samples: usize, bytes_per_sample: usize, overhead: f64) -> Result<(), Error> {
    let needed = samples as f64 * bytes_per_sample as f64 * overhead;
    let refuse = |what: String| {
        Err(Error::Usage(format!(
            "--duration / sim.duration_s over --dt / sim.dt_s is {samples} samples, which \
             would need about {} of memory, and {what}: shorten the duration (a landing \
             settles in seconds) or coarsen the step",
            bytes(needed)
        )))
    };
    if let Some(free) = available_bytes().filter(|&free| needed > free as f64) {
        return refuse(format!("this machine has {} free", bytes(free as f64)));
    }
    // An address-space limit (`ulimit -v`) fails an allocation long before
    // the machine runs out: the process would abort (exit 134) mid-run.
    if let Some(left) = address_space_left().filter(|&left| needed > left as f64) {
        return refuse(format!(
            "this process may map only {} more (its address-space limit, ulimit -v)",
            bytes(left as f64)
        ));
    }
    Ok(())
}

/// What the address-space limit (RLIMIT_AS, `ulimit -v`) leaves this
/// process to map (bytes): the soft limit less what it has mapped now;
/// None without a limit or off Linux.
fn address_space_left() -> Option<u64> {
    let limits = std::fs::read_to_string("/proc/self/limits").ok()?;
    let soft = limits
        .lines()
        .find_map(|l| l.strip_prefix("Max address space"))?
        .split_whitespace()
        .next()?
        .parse::<u64>()
        .ok()?; // "unlimited" does not parse
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let mapped_kib: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmSize:"))?
        .split_whitespace()
        .next()?
        .parse()
        .ok()?;
    Some(soft.saturating_sub(mapped_kib * 1024))
}

/// A size in GB or MB, as `free` prints it.
fn bytes(b: f64) -> String {
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.0} MB", b / 1e6)
    }
}

/// The memory available now (bytes), as sysinfo reads it from the system
/// (Linux's `MemAvailable`); None where it cannot.
fn available_bytes() -> Option<u64> {
    if !sysinfo::IS_SUPPORTED_SYSTEM {
        return None;
    }
    let mut system = sysinfo::System::new();
    system.refresh_memory();
    Some(system.available_memory()).filter(|&b| b > 0)
}
