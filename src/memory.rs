//! The memory a landing's samples take, checked before it runs.
//!
//! A landing keeps every sample: its figures, its recording and its tables
//! are made from them at the end. One that would not fit in the memory the
//! machine has free is refused before it starts, saying how much it needs,
//! rather than left to the kernel's out-of-memory killer an hour in.

use crate::error::Error;

/// What a `land` holds at its peak over its samples' own bytes, with a
/// recording and a `--csv` table built from them: `resident` measured as
/// peak resident memory (3D at `--duration 120`, 2.5 kB a landing's sample
/// for 736 B of frame; 1-DOF at `--duration 1200`, 300 B for 48 B of
/// sample, most of it the recording's columns), `mapped` what it maps of
/// address space under a limit, with one allocator arena
/// ([`one_arena_under_a_limit`]).
#[derive(Debug, Clone, Copy)]
pub struct Overhead {
    pub resident: f64,
    pub mapped: f64,
}

/// 3D: mapped fitted to where unrecorded landings stop fitting under
/// `ulimit -v 400000` with the check off (past 200 s; this lets 120 s
/// through). A recorded one counts its resident figure instead: the
/// recording's buffers hold what its writer thread has not yet drained, so
/// its peak is a race (one law landed 120 s twice, then aborted at 105 s;
/// five laws abort at 40 s), and this lets 54 s through.
pub const OVERHEAD_3D: Overhead = Overhead {
    resident: 3.5,
    mapped: 1.7,
};
/// 1-DOF: its resident figure for its mapped one too (not measured at a
/// limit: its samples are 48 B, a limit is met past hours of landing).
pub const OVERHEAD_1DOF: Overhead = Overhead {
    resident: 6.5,
    mapped: 6.5,
};

/// The address space a `land` maps beside its samples: the program and its
/// libraries (19 MB of peak mapped memory for a 1 s landing, one arena).
pub const LAND_BESIDE: f64 = 25e6;

/// The address space a Rerun recording maps beyond its samples' share:
/// its threads' stacks and buffers (a 1 s recorded landing peaks at 39 MB
/// mapped, 20 MB more than unrecorded, one arena).
pub const RECORDER_ADDRESS_SPACE: f64 = 30e6;

/// What a campaign's landing keeps until its rows are written, gathered
/// with one arena ([`one_arena_under_a_limit`]): its row in its chunk and
/// its copy in the one vector they are gathered into (peak mapped memory
/// 314 MB for 200,000 samples of dispersed-s2, two laws, 601 MB for
/// 400,000: 716 B a landing and 28 MB beside; resident, 550 B a landing).
/// With some margin: under `ulimit -v 400000` this lets 230,000 samples
/// through, under `ulimit -v 1000000` 610,000.
pub const CAMPAIGN_ROW_MAPPED: f64 = 800.0;
pub const CAMPAIGN_ROW_RESIDENT: f64 = 600.0;
pub const CAMPAIGN_BESIDE: f64 = 40e6;

/// Refuse a campaign of `landings` landings whose rows would not fit
/// (under `ulimit -v 1000000` 700,000 samples of dispersed-s2 aborted, exit
/// 134, gathering its rows).
pub fn check_rows_fit(landings: usize) -> Result<(), Error> {
    let needed = landings as f64 * CAMPAIGN_ROW_RESIDENT;
    let mapped = landings as f64 * CAMPAIGN_ROW_MAPPED;
    room_for(needed, mapped, CAMPAIGN_BESIDE).map_err(|why| {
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
/// system says, through sysinfo; elsewhere nothing is refused), or under
/// an address-space limit; `recorded` counts a recording's
/// [`RECORDER_ADDRESS_SPACE`] against the limit.
pub fn check_fits(
    samples: usize,
    bytes_per_sample: usize,
    overhead: Overhead,
    recorded: bool,
) -> Result<(), Error> {
    let bytes_kept = samples as f64 * bytes_per_sample as f64;
    let needed = bytes_kept * overhead.resident;
    let recorder = if recorded {
        RECORDER_ADDRESS_SPACE
    } else {
        0.0
    };
    let mapped = bytes_kept
        * if recorded {
            overhead.resident
        } else {
            overhead.mapped
        };
    room_for(needed, mapped, LAND_BESIDE + recorder).map_err(|why| {
        Error::Usage(format!(
            "--duration / sim.duration_s over --dt / sim.dt_s is {samples} samples, which \
             would need about {} of memory, and {why}: shorten the duration (a landing \
             settles in seconds) or coarsen the step",
            bytes(needed)
        ))
    })
}

/// Whether `resident` bytes fit in the memory available now, and `mapped`
/// bytes under an address-space limit (`ulimit -v`) beside `beside`, the
/// rest of the process's address space at the work's peak (a measured
/// constant, or what is mapped now if more: a library inside a larger
/// program): else why not, in words ("this machine has 1.2 GB free"). A
/// constant rather than what is mapped at the check, so that the same
/// command gets the same answer.
pub fn room_for(resident: f64, mapped: f64, beside: f64) -> Result<(), String> {
    if let Some(free) = available_bytes().filter(|&free| resident > free as f64) {
        return Err(format!("this machine has {} free", bytes(free as f64)));
    }
    // An address-space limit fails an allocation long before the machine
    // runs out: the process would abort (exit 134) mid-run.
    if let Some((limit, now)) = address_space() {
        let beside = beside.max(now as f64);
        if mapped + beside > limit as f64 {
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

/// Under an address-space limit, one allocator arena for every thread.
/// glibc reserves 64 MB of address space for the arena of each thread
/// that allocates, mapped or not: under `ulimit -v` those reservations,
/// not the memory in use, decided whether a run fit, and by how its
/// threads raced (under 400 MB a 16 s recorded landing aborted one run in
/// three and 20 s landed; with one arena 120 s lands). Threads then share
/// the one arena's lock: only where a limit makes address space the scarce
/// thing. Call before any thread starts; without a limit, nothing changes.
pub fn one_arena_under_a_limit() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    if address_space().is_some() {
        // SAFETY: mallopt only sets a tunable of glibc's allocator; it is
        // called before any other thread exists.
        unsafe {
            libc::mallopt(libc::M_ARENA_MAX, 1);
        }
    }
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
