//! The cluster examples run as users run them (issue 22).
//!
//! `examples/slurm-campaign.sbatch` and `examples/slurm-envelope.sbatch`
//! are submitted unchanged to a one-node Slurm cluster started here
//! (munged, slurmctld and slurmd on a `slurm.conf` generated for this host
//! and its cores, all in a temporary folder, on ports of their own), as the
//! examples' headers say: a job array, then the merge with
//! `--dependency=afterok`. The merged rows must be the unsharded run's to
//! the byte. A cancelled task must leave a merge that names its shard and
//! fails; resubmitted alone, it completes the run. The cluster is stopped
//! and its folder removed at the end, also when a check fails.
//!
//! Starting Slurm needs root and the `slurm-wlm` and `munge` packages
//! (installed with apt-get when missing). Where it cannot start the test
//! says why and passes, except under CI (`CI=true`), where it must run:
//!
//!     cargo test --release --test slurm -- --include-ignored --nocapture
//!
//! The Kubernetes Indexed Job is checked without a cluster (no registry
//! here serves kubeconform or the Kubernetes schema): its fields, and its
//! command run as one pod would run it.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_touchdown");

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

fn run(cmd: &mut Command) -> Result<Output, String> {
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
    if out.status.success() {
        Ok(out)
    } else {
        Err(format!(
            "{cmd:?} failed ({}): {}{}",
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

fn text(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

/// A free TCP port on this host (the kernel's pick, released for Slurm).
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

fn on_path(program: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {program}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// slurm-wlm and munge, installed with apt-get if they are missing.
fn install() -> Result<(), String> {
    let daemons = ["slurmctld", "slurmd", "sbatch", "munged"];
    if daemons.iter().all(|d| on_path(d)) {
        return Ok(());
    }
    let apt = |args: &[&str]| {
        run(Command::new("apt-get")
            .args(args)
            .env("DEBIAN_FRONTEND", "noninteractive"))
    };
    let packages = [
        "install",
        "-y",
        "--no-install-recommends",
        "slurm-wlm",
        "munge",
    ];
    apt(&packages)
        .or_else(|_| apt(&["update"]).and_then(|_| apt(&packages)))
        .map_err(|e| format!("slurm-wlm and munge are not installed, and apt-get failed: {e}"))?;
    Ok(())
}

/// A one-node Slurm cluster in a folder of its own.
struct Cluster {
    dir: tempfile::TempDir,
    conf: PathBuf,
    socket: PathBuf,
}

impl Cluster {
    fn start() -> Result<Cluster, String> {
        // SAFETY: geteuid has no preconditions.
        if unsafe { libc::geteuid() } != 0 {
            return Err("Slurm's daemons run as root here, and this is not root".into());
        }
        install()?;
        let dir = tempfile::Builder::new()
            .prefix("touchdown-slurm-")
            .tempdir()
            .map_err(|e| e.to_string())?;
        let root = dir.path().to_path_buf();
        let socket = root.join("munge/munge.sock");
        // Stopped and removed from here on, whatever fails.
        let cluster = Cluster {
            conf: root.join("slurm.conf"),
            socket: socket.clone(),
            dir,
        };
        for sub in ["munge", "state", "spool", "log"] {
            std::fs::create_dir_all(root.join(sub)).map_err(|e| e.to_string())?;
        }
        // munged insists on a private folder and key.
        use std::io::Read;
        use std::os::unix::fs::PermissionsExt;
        let private = |p: &Path, mode: u32| {
            std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode))
                .map_err(|e| e.to_string())
        };
        private(&root.join("munge"), 0o700)?;
        let mut key = [0u8; 1024];
        std::fs::File::open("/dev/urandom")
            .and_then(|mut f| f.read_exact(&mut key))
            .map_err(|e| e.to_string())?;
        std::fs::write(root.join("munge/munge.key"), key).map_err(|e| e.to_string())?;
        private(&root.join("munge/munge.key"), 0o600)?;
        let path = |p: &str| root.join(p).display().to_string();
        run(Command::new("munged").args([
            "--force",
            &format!("--socket={}", socket.display()),
            &format!("--key-file={}", path("munge/munge.key")),
            &format!("--log-file={}", path("munge/munged.log")),
            &format!("--pid-file={}", path("munge/munged.pid")),
            &format!("--seed-file={}", path("munge/munged.seed")),
        ]))?;
        let host = text(&run(Command::new("hostname").arg("-s"))?);
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        let settings = format!(
            "ClusterName=touchdown\n\
             SlurmctldHost={host}(127.0.0.1)\n\
             SlurmUser=root\nSlurmdUser=root\n\
             SlurmctldPort={}\nSlurmdPort={}\n\
             AuthType=auth/munge\nAuthInfo=socket={}\n\
             StateSaveLocation={}\nSlurmdSpoolDir={}\n\
             SlurmctldPidFile={}\nSlurmdPidFile={}\n\
             SlurmctldLogFile={}\nSlurmdLogFile={}\n\
             ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n\
             SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n\
             JobCompType=jobcomp/none\nAccountingStorageType=accounting_storage/none\n\
             MpiDefault=none\nReturnToService=2\nMinJobAge=3600\n\
             NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} State=UNKNOWN\n\
             PartitionName=touchdown Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n",
            free_port(),
            free_port(),
            socket.display(),
            path("state"),
            path("spool"),
            path("slurmctld.pid"),
            path("slurmd.pid"),
            path("log/slurmctld.log"),
            path("log/slurmd.log"),
        );
        std::fs::write(&cluster.conf, settings).map_err(|e| e.to_string())?;
        run(cluster.slurm("slurmctld").arg("-c"))?;
        run(cluster.slurm("slurmd").arg("-c"))?;
        // Up when the node is idle.
        let t0 = Instant::now();
        loop {
            let state = cluster.slurm("sinfo").args(["-h", "-o", "%T"]).output();
            if state.is_ok_and(|o| text(&o) == "idle") {
                return Ok(cluster);
            }
            if t0.elapsed() > Duration::from_secs(60) {
                return Err(format!(
                    "the node did not come up in 60 s; slurmd's log:\n{}",
                    std::fs::read_to_string(cluster.dir.path().join("log/slurmd.log"))
                        .unwrap_or_default()
                ));
            }
            std::thread::sleep(Duration::from_millis(200));
        }
    }

    /// A Slurm command on this cluster's configuration.
    fn slurm(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", &self.conf);
        c
    }

    /// Submit with `sbatch --parsable` from `cwd`: the job's id.
    fn submit(&self, cwd: &Path, args: &[&str]) -> String {
        let out = run(self
            .slurm("sbatch")
            .arg("--parsable")
            .args(args)
            .current_dir(cwd))
        .unwrap_or_else(|e| panic!("{e}"));
        text(&out).split(';').next().expect("an id").to_string()
    }

    /// Submit an array (`array`: its sbatch arguments) from `dir`, and
    /// `merge` to run after it with `--dependency=afterok`, as the
    /// examples' headers say; wait for both: all `tasks` tasks and the
    /// merge completed.
    fn array_then_merge(
        &self,
        dir: &Path,
        what: &str,
        array: &[&str],
        tasks: usize,
        merge: &str,
        limit: Duration,
    ) {
        let id = self.submit(dir, array);
        let after = format!("--dependency=afterok:{id}");
        let merge = self.submit(dir, &[&after, "--output=merge-%j.log", "--wrap", merge]);
        let states = self.wait(&id, limit);
        let done = states.iter().filter(|(_, s)| s == "COMPLETED").count();
        println!("{what}: array job {id}, {done} of {tasks} tasks completed");
        assert_eq!(done, tasks, "{states:?}");
        let merged = self.wait(&merge, limit);
        assert_eq!(merged[0].1, "COMPLETED", "the merge job: {merged:?}");
    }

    /// Each task of job `id` and its final state, once none is left
    /// pending or running (at most `limit`).
    fn wait(&self, id: &str, limit: Duration) -> Vec<(String, String)> {
        let t0 = Instant::now();
        loop {
            let out = run(self.slurm("scontrol").args(["show", "job", "-o", id]))
                .unwrap_or_else(|e| panic!("{e}"));
            let field = |line: &str, key: &str| {
                line.split_whitespace()
                    .find_map(|f| f.strip_prefix(key))
                    .unwrap_or("")
                    .to_string()
            };
            let tasks: Vec<(String, String)> = text(&out)
                .lines()
                .map(|l| (field(l, "ArrayTaskId="), field(l, "JobState=")))
                .collect();
            let live = [
                "PENDING",
                "RUNNING",
                "CONFIGURING",
                "COMPLETING",
                "SUSPENDED",
            ];
            if !tasks.iter().any(|(_, s)| live.contains(&s.as_str())) {
                return tasks;
            }
            assert!(
                t0.elapsed() < limit,
                "job {id} not done in {limit:?}: {tasks:?}"
            );
            std::thread::sleep(Duration::from_millis(250));
        }
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = self.slurm("scontrol").arg("shutdown").output();
        let _ = Command::new("munged")
            .args(["--stop", &format!("--socket={}", self.socket.display())])
            .output();
        // The daemons gone before their folder is removed.
        let root = self.dir.path();
        let t0 = Instant::now();
        for pid in ["slurmctld.pid", "slurmd.pid", "munge/munged.pid"] {
            let Some(pid) = std::fs::read_to_string(root.join(pid))
                .ok()
                .and_then(|p| p.trim().parse::<i32>().ok())
            else {
                continue;
            };
            // SAFETY: kill with signal 0 or SIGKILL on a pid the daemon wrote.
            while unsafe { libc::kill(pid, 0) } == 0 {
                if t0.elapsed() > Duration::from_secs(10) {
                    unsafe { libc::kill(pid, libc::SIGKILL) };
                    break;
                }
                std::thread::sleep(Duration::from_millis(100));
            }
        }
    }
}

/// The campaign's rows and JSON summary, unsharded, beside `dir`'s.
fn unsharded(dir: &Path, model: &str, samples: &str) -> Vec<u8> {
    let rows = dir.join("unsharded.csv");
    let out = common::touchdown(&[
        "batch",
        "--campaign",
        "dispersed-s2",
        "--model",
        model,
        "--samples",
        samples,
        "--quiet",
        "--rows",
        rows.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::read(rows).unwrap()
}

/// What the merge job wrote: every sample landed once under both laws.
fn check_summary(dir: &Path, samples: usize) {
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("out/summary.json")).unwrap()).unwrap();
    assert_eq!(json["samples"], samples, "{json}");
    assert_eq!(json["landed_samples"], samples, "{json}");
    let dampers = json["dampers"].as_array().unwrap();
    assert_eq!(dampers.len(), 2);
    for d in dampers {
        assert_eq!(d["landings"], samples, "{d}");
        assert_eq!(d["not_landings"].as_array().map(Vec::len), Some(0), "{d}");
    }
}

#[test]
#[ignore = "starts a one-node Slurm cluster as root; .ci/run runs it (--include-ignored)"]
fn the_examples_job_arrays_run_on_slurm() {
    let t0 = Instant::now();
    let cluster = match Cluster::start() {
        Ok(c) => c,
        Err(why) if !in_ci() => {
            eprintln!("Slurm test skipped: {why}");
            return;
        }
        Err(why) => panic!("under CI the Slurm test must run: {why}"),
    };
    let version = text(&run(cluster.slurm("sbatch").arg("--version")).unwrap());
    println!(
        "{version}: one node, up in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    let limit = Duration::from_secs(600);
    let script = example("slurm-campaign.sbatch");
    let script = script.to_str().unwrap();

    // Both models, four shards each, merged after the array as the
    // example's header says.
    for (model, samples) in [("1dof", 8), ("3d", 4)] {
        let dir = cluster.dir.path().join(format!("campaign-{model}"));
        std::fs::create_dir_all(&dir).unwrap();
        let export = format!(
            "--export=ALL,TOUCHDOWN={BIN},CAMPAIGN=dispersed-s2,MODEL={model},SAMPLES={samples}"
        );
        cluster.array_then_merge(
            &dir,
            model,
            &["--array=0-3", &export, script],
            4,
            &format!("{BIN} merge out/shards/*.csv --rows out/rows.csv --json -o out/summary.json"),
            limit,
        );
        assert!(
            std::fs::read(dir.join("out/rows.csv")).unwrap()
                == unsharded(&dir, model, &samples.to_string()),
            "{model}: the merged rows differ from the unsharded run's"
        );
        check_summary(&dir, samples);
    }

    // A task cancelled before it runs: the merge names its shard and
    // fails; resubmitted alone (its split named), the run is whole.
    let dir = cluster.dir.path().join("cancelled");
    std::fs::create_dir_all(&dir).unwrap();
    let export = format!("--export=ALL,TOUCHDOWN={BIN},MODEL=1dof,SAMPLES=8");
    let array = cluster.submit(&dir, &["--hold", "--array=0-3", &export, script]);
    run(cluster.slurm("scancel").arg(format!("{array}_2"))).unwrap();
    run(cluster.slurm("scontrol").args(["release", &array])).unwrap();
    let tasks = cluster.wait(&array, limit);
    // Slurm keeps no record of a task cancelled while pending, or calls
    // it CANCELLED: either way it did not run.
    let ran: Vec<&str> = tasks
        .iter()
        .filter(|(_, s)| s == "COMPLETED")
        .map(|(id, _)| id.as_str())
        .collect();
    assert!(ran.len() == 3 && !ran.contains(&"2"), "{tasks:?}");
    let shards: Vec<String> = (0..4)
        .map(|i| dir.join(format!("out/shards/shard-{i}.csv")))
        .filter(|p| p.exists())
        .map(|p| p.display().to_string())
        .collect();
    assert_eq!(shards.len(), 3, "{tasks:?}");
    let args = |extra: &[String]| {
        let mut a = vec!["merge".to_string()];
        a.extend(extra.iter().cloned());
        a.extend([
            "--rows".into(),
            dir.join("out/rows.csv").display().to_string(),
        ]);
        a
    };
    let out = common::touchdown(&args(&shards).iter().map(String::as_str).collect::<Vec<_>>());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("shard 2 (--shard 2/4)"), "{err}");
    assert!(
        !dir.join("out/rows.csv").exists(),
        "a failed merge wrote rows"
    );
    let again = cluster.submit(&dir, &["--array=2", &format!("{export},SHARDS=4"), script]);
    let tasks = cluster.wait(&again, limit);
    assert_eq!(tasks[0].1, "COMPLETED", "{tasks:?}");
    let all: Vec<String> = (0..4)
        .map(|i| {
            dir.join(format!("out/shards/shard-{i}.csv"))
                .display()
                .to_string()
        })
        .collect();
    let out = common::touchdown(&args(&all).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        std::fs::read(dir.join("out/rows.csv")).unwrap() == unsharded(&dir, "1dof", "8"),
        "the resubmitted run's rows differ from the unsharded run's"
    );

    // The envelope's array: its lines in three shards, put back together.
    let dir = cluster.dir.path().join("envelope");
    std::fs::create_dir_all(&dir).unwrap();
    let envelope = common::write_file(
        &dir,
        "small.toml",
        "name = \"small\"\nvehicle = \"booster\"\nscenario = \"S2\"\n\
         dampers = [\"mr\", \"passive\"]\nduration_s = 3.0\nengine = \"reduced\"\n\
         [x]\ninput = \"slope_deg\"\nfrom = 0.0\nto = 10.0\nsteps = 3\n\
         [y]\ninput = \"drift_mps\"\nfrom = 0.0\nto = 1.0\nsteps = 3\n\
         [boundary]\nalong = \"x\"\niterations = 2\n",
    );
    let export = format!("--export=ALL,TOUCHDOWN={BIN},ENVELOPE={envelope}");
    let script = example("slurm-envelope.sbatch");
    cluster.array_then_merge(
        &dir,
        "envelope",
        &["--array=0-2", &export, script.to_str().unwrap()],
        3,
        &format!(
            "{BIN} envelope --envelope {envelope} --merge out/envelope/lines-*.csv --json -o out/envelope.json"
        ),
        limit,
    );
    let whole = common::touchdown(&["envelope", "--envelope", &envelope, "--quiet", "--json"]);
    assert!(
        whole.status.success(),
        "{}",
        String::from_utf8_lossy(&whole.stderr)
    );
    assert!(
        std::fs::read(dir.join("out/envelope.json")).unwrap() == whole.stdout,
        "the merged envelope differs from the unsharded run's"
    );
    println!("Slurm test: {:.1} s", t0.elapsed().as_secs_f64());
}

/// The Kubernetes Indexed Job: the fields an indexed campaign needs, and
/// its command, run as pod 3 would run it (with fewer samples), lands its
/// shard.
#[test]
fn the_kubernetes_job_runs_one_shard_per_index() {
    let yaml = std::fs::read_to_string(example("k8s-campaign-job.yaml")).unwrap();
    let value = |key: &str| {
        yaml.lines()
            .find_map(|l| l.trim().strip_prefix(&format!("{key}:")))
            .map(|v| v.split('#').next().unwrap().trim().to_string())
            .unwrap_or_else(|| panic!("no {key}"))
    };
    assert_eq!(value("apiVersion"), "batch/v1");
    assert_eq!(value("kind"), "Job");
    assert_eq!(value("completionMode"), "Indexed");
    assert_eq!(value("restartPolicy"), "Never");
    let completions: usize = value("completions").parse().unwrap();
    let parallelism: usize = value("parallelism").parse().unwrap();
    assert!(
        parallelism <= completions,
        "{parallelism} pods for {completions} shards"
    );
    // The command: the lines after `- >-` up to the next key, folded.
    let start = yaml.find("- >-").expect("a folded command");
    let command: String = yaml[start + 4..]
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().ends_with(':') && !l.contains(": "))
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        command.contains(&format!(
            "--shard \"${{JOB_COMPLETION_INDEX}}/{completions}\""
        )),
        "the shard count is not `completions`: {command}"
    );
    let dir = tempfile::tempdir().unwrap();
    let command = command
        .replace("--samples 1000", &format!("--samples {completions}"))
        .replace("/results", dir.path().to_str().unwrap())
        .replacen("touchdown", BIN, 1);
    let out = Command::new("sh")
        .args(["-c", &command])
        .env("JOB_COMPLETION_INDEX", "3")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{command}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = std::fs::read_to_string(dir.path().join("shard-3.csv")).unwrap();
    // Shard 3 of 16 over 16 samples is sample 3, under both laws.
    let samples: Vec<&str> = rows
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(5).unwrap())
        .collect();
    assert_eq!(samples, ["3", "3"], "{rows}");
}
