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

/// The address space a `land` maps beside its samples, at its check and
/// after: the program, its libraries and the allocator arenas of threads
/// started before it (measured at the check: 22 MB, or 89 MB when a
/// thread's 64 MB arena is mapped by then). The most of the two, so the
/// same command gets the same answer whichever way the threads raced.
pub const LAND_BESIDE: f64 = 90e6;

/// The address space a Rerun recording maps beyond its samples' share of
/// [`OVERHEAD_3D`]: its threads' stacks and allocator arenas (glibc reserves
/// up to 64 MB an arena). Measured on the booster under `ulimit -v 400000`
/// with the check off: 20 s recorded every time (132 MB of samples by the
/// overheads above), 22 s (145 MB) aborted two runs in three (exit 134),
/// 25 s could not start the recorder's threads and 30 s always aborted; so
/// 18 s is the longest let through. Unlimited, a recording adds 430 MB of VmPeak, most
/// of it reserved and never touched, so it counts against an address-space
/// limit only, not the free memory.
pub const RECORDER_ADDRESS_SPACE: f64 = 200e6;

/// What a campaign's landing keeps until its rows are written: its row and
/// its share of the vectors that gather them (measured as the growth of
/// peak mapped memory from 100,000 to 200,000 samples of dispersed-s2, two
/// laws: 99 MB for 200,000 landings; resident, 80 MB).
pub const CAMPAIGN_ROW_BYTES: f64 = 500.0;

/// The address space a campaign maps beside its rows on `threads` worker
/// threads: the program and a 64 MB allocator arena (and a stack) for each
/// thread that lands. Fitted to where dispersed-s2 stops fitting under
/// `ulimit -v` with the check off: 2 threads at 300, 400 and 600 MB of
/// limit (60-70k, 150-170k and 370-400k samples: 230-250 MB beside the
/// rows), 1, 4 and 8 threads at 400 MB (past 230k, 50-70k and 10-30k
/// samples). Conservative where arenas stop being made for want of room
/// (8 threads under 400 MB), exact to about 10% elsewhere.
pub fn campaign_beside(threads: usize) -> f64 {
    150e6 + 50e6 * threads as f64
}

/// Refuse a campaign of `landings` landings on `threads` threads whose rows
/// would not fit (under `ulimit -v 400000` 200,000 samples of dispersed-s2
/// aborted, exit 134, growing a vector of rows; 50,000 land).
pub fn check_rows_fit(landings: usize, threads: usize) -> Result<(), Error> {
    let needed = landings as f64 * CAMPAIGN_ROW_BYTES;
    room_for(needed, campaign_beside(threads)).map_err(|why| {
        let fewer_threads = if threads > 1 {
            format!(" (its {threads} threads map about 50 MB each: fewer --threads leave room)")
        } else {
            String::new()
        };
        Error::Usage(format!(
            "{landings} landings' rows would need about {} of memory until they are written, \
             and {why}{fewer_threads}: fewer --samples, or land them in shards (--shard I/N) \
             and merge their rows",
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
    room_for(needed, LAND_BESIDE + recorder).map_err(|why| {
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

/// Whether `needed` bytes fit in the memory available now, and under an
/// address-space limit (`ulimit -v`) with `beside`, the rest of the
/// process's address space at the work's peak (a measured constant, or
/// what is mapped now if more: a library inside a larger program): else
/// why not, in words ("this machine has 1.2 GB free"). A constant rather
/// than what is mapped at the check, because threads map their arenas
/// when they first allocate and the check would answer by their race.
pub fn room_for(needed: f64, beside: f64) -> Result<(), String> {
    if let Some(free) = available_bytes().filter(|&free| needed > free as f64) {
        return Err(format!("this machine has {} free", bytes(free as f64)));
    }
    // An address-space limit fails an allocation long before the machine
    // runs out: the process would abort (exit 134) mid-run.
    if let Some((limit, mapped)) = address_space() {
        let beside = beside.max(mapped as f64);
        if needed + beside > limit as f64 {
            return Err(format!(
                "this process may map only {} in all (its address-space limit, ulimit -v), \
                 about {} of it beside this",
                bytes(limit as f64),
                bytes(beside)
            ));
        }
    }
    Ok(())
}

/// The address-space limit (RLIMIT_AS, `ulimit -v`, the soft one) and
/// what this process has mapped now (bytes); None without a limit or off
/// Linux.
fn address_space() -> Option<(u64, u64)> {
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
    Some((soft, mapped_kib * 1024))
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
