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

/// The address space a Rerun recording maps beyond its samples' share of
/// [`OVERHEAD_3D`]: its threads' stacks and allocator arenas (glibc reserves
/// up to 64 MB an arena). Measured under `ulimit -v 400000` on the
/// booster: 20 s land recorded and 25 s aborted (exit 134), about 140 MB
/// mapped at the check; unlimited, a recording adds 430 MB of VmPeak, most
/// of it reserved and never touched, so it counts against an address-space
/// limit only, not the free memory.
pub const RECORDER_ADDRESS_SPACE: f64 = 200e6;

/// What a campaign's landing keeps until its rows are written: its row and
/// its share of the vectors that gather them (measured as the growth of
/// peak mapped memory from 100,000 to 200,000 samples of dispersed-s2, two
/// laws: 99 MB for 200,000 landings; resident, 80 MB).
pub const CAMPAIGN_ROW_BYTES: f64 = 500.0;
/// The address space threads may still reserve for their allocator arenas
/// (glibc: up to 64 MB each) after the check: two, the gathering thread's
/// and a worker's (mapped at the check or not, 151 to 218 MB in all; the
/// campaign's peak less its rows' is 222 MB).
pub const THREAD_ARENA_BYTES: f64 = 128e6;

/// Refuse a campaign of `landings` landings whose rows would not fit
/// (under `ulimit -v 400000` 200,000 samples of dispersed-s2 aborted, exit
/// 134, growing a vector of rows; 50,000 land).
pub fn check_rows_fit(landings: usize) -> Result<(), Error> {
    let needed = landings as f64 * CAMPAIGN_ROW_BYTES;
    room_for(needed, THREAD_ARENA_BYTES).map_err(|why| {
        Error::Usage(format!(
            "{landings} landings' rows would need about {} of memory until they are written, \
             and {why}: fewer --samples, or land them in shards (--shard I/N) and merge their \
             rows",
            bytes(needed)
        ))
    })
}

/// Refuse a run of `samples` samples of `bytes_per_sample` each (times
/// `overhead`) when it would not fit in the memory available now (where the
/// system says, through sysinfo; elsewhere nothing is refused); `recorded`
/// counts a recording's [`RECORDER_ADDRESS_SPACE`] against an address-space
/// limit.
pub fn check_fits(
    samples: usize,
    bytes_per_sample: usize,
    overhead: f64,
    recorded: bool,
) -> Result<(), Error> {
    let needed = samples as f64 * bytes_per_sample as f64 * overhead;
    let recorder = if recorded {
        RECORDER_ADDRESS_SPACE
    } else {
        0.0
    };
    room_for(needed, recorder).map_err(|why| {
        let threads = if recorded {
            format!(
                " (with {} for the recording's threads: --no-rrd leaves them out)",
                bytes(RECORDER_ADDRESS_SPACE)
            )
        } else {
            String::new()
        };
        Error::Usage(format!(
            "--duration / sim.duration_s over --dt / sim.dt_s is {samples} samples, which \
             would need about {} of memory, and {why}{threads}: shorten the duration (a \
             landing settles in seconds) or coarsen the step",
            bytes(needed)
        ))
    })
}

/// Whether `needed` bytes fit in the memory available now, and `needed`
/// plus `reserved` in what an address-space limit (`ulimit -v`) leaves:
/// else why not, in words ("this machine has 1.2 GB free").
pub fn room_for(needed: f64, reserved: f64) -> Result<(), String> {
    if let Some(free) = available_bytes().filter(|&free| needed > free as f64) {
        return Err(format!("this machine has {} free", bytes(free as f64)));
    }
    // An address-space limit fails an allocation long before the machine
    // runs out: the process would abort (exit 134) mid-run.
    if let Some(left) = address_space_left().filter(|&left| needed + reserved > left as f64) {
        return Err(format!(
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
pub fn bytes(b: f64) -> String {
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
