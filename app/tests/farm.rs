//! The render farm (issue 29): `lookdev farm` on a real Slurm, the one-machine cluster of
//! `scripts/slurm-local.sh` (munged, slurmctld, slurmd under a temporary folder, on ports
//! no other cluster uses). A 3-chunk render of the story sequence at 128x72 is planned and
//! submitted with one chunk's first attempt made to fail (the task's test hook
//! `LOOKDEV_FARM_FAIL_CHUNK`); `farm status` names exactly that chunk as failed with its
//! log; `farm resume` submits it alone; then every frame is on disk, byte for byte a local
//! `render --sequence` of the same range, and the other chunks' frames were not rendered
//! again. The cluster is stopped by a guard, also when an assertion fails.
//!
//! It needs root and Debian's `slurmctld slurmd slurm-client munge` (what
//! `scripts/setup-machine.sh`'s `setup_machine test` installs): without them it fails,
//! saying what to install. It never skips.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant, SystemTime};

use common::{lookdev, out_dir, repo, run_err, run_ok};

const SEQUENCE: &str = "presets/story-sequence.sequence.ron";
/// Frames 44..55 in chunks of 4: the cut at frame 48 (into the side push, warm-dusk look)
/// starts chunk 1.
const FRAMES: (u32, u32) = (44, 55);

/// The one-machine cluster, stopped when dropped.
struct Cluster {
    dir: PathBuf,
    ports: (u16, u16),
    conf: PathBuf,
}

impl Cluster {
    fn start(dir: &Path) -> Cluster {
        let ports = (free_port(), free_port());
        // The guard first: a start that fails half way is stopped too.
        let cluster = Cluster { dir: dir.to_path_buf(), ports, conf: dir.join("slurm.conf") };
        let out = cluster.script("start");
        assert!(
            out.status.success(),
            "scripts/slurm-local.sh start failed: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        cluster
    }

    fn script(&self, verb: &str) -> std::process::Output {
        Command::new("bash")
            .arg(repo("scripts/slurm-local.sh"))
            .arg(verb)
            .env("LOOKDEV_SLURM_DIR", &self.dir)
            .env("LOOKDEV_SLURM_PORT", self.ports.0.to_string())
            .env("LOOKDEV_SLURMD_PORT", self.ports.1.to_string())
            .output()
            .expect("run scripts/slurm-local.sh")
    }

    /// `lookdev` talking to this cluster.
    fn lookdev(&self) -> Command {
        let mut cmd = lookdev();
        cmd.env("SLURM_CONF", &self.conf);
        cmd
    }

    /// The end of the daemons' logs, for a failure's message.
    fn logs(&self) -> String {
        ["slurmctld.log", "slurmd.log"]
            .iter()
            .map(|name| {
                let text = std::fs::read_to_string(self.dir.join("log").join(name)).unwrap_or_default();
                let lines: Vec<&str> = text.lines().collect();
                format!("--- {name}\n{}\n", lines[lines.len().saturating_sub(15)..].join("\n"))
            })
            .collect()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let out = self.script("stop");
        if !out.status.success() {
            eprintln!("scripts/slurm-local.sh stop failed: {}", String::from_utf8_lossy(&out.stderr));
        }
    }
}

/// A TCP port free now on this machine.
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
}

/// Fails, saying what to install, unless this runs as root with the Slurm packages.
fn require_root_and_slurm() {
    use std::os::unix::fs::MetadataExt as _;
    let uid = std::fs::metadata("/proc/self").map(|m| m.uid()).unwrap_or(u32::MAX);
    assert_eq!(uid, 0, "the farm test runs a one-machine Slurm cluster, which needs root: run the tests as root");
    let path = std::env::var("PATH").unwrap_or_default() + ":/usr/sbin:/sbin";
    let missing: Vec<&str> = ["munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel"]
        .into_iter()
        .filter(|tool| !path.split(':').any(|dir| Path::new(dir).join(tool).is_file()))
        .collect();
    assert!(
        missing.is_empty(),
        "the farm test needs Slurm and munge ({} missing): apt-get install -y slurmctld slurmd slurm-client munge \
         (scripts/setup-machine.sh's `setup_machine test`, which ./test runs, installs them)",
        missing.join(", ")
    );
}

/// Each chunk's state word in a `farm status` report ("done", "failed", ...).
fn chunk_states(report: &str) -> Vec<String> {
    report
        .lines()
        .filter(|l| l.starts_with("chunk "))
        .map(|l| {
            let after = l.split_whitespace().skip(4).collect::<Vec<_>>();
            if after[0] == "not" { "not submitted".to_string() } else { after[0].to_string() }
        })
        .collect()
}

/// Polls `farm status` until no chunk is pending or running; the last report.
fn wait_for_queue(cluster: &Cluster, job: &Path, limit: Duration) -> String {
    let start = Instant::now();
    loop {
        let report = run_ok(cluster.lookdev().args(["farm", "status"]).arg(job));
        if !chunk_states(&report).iter().any(|s| s == "pending" || s == "running") {
            return report;
        }
        assert!(start.elapsed() < limit, "the job did not end within {limit:?}:\n{report}\n{}", cluster.logs());
        std::thread::sleep(Duration::from_millis(500));
    }
}

fn frames_of(dir: &Path, (first, last): (u32, u32)) -> BTreeMap<u32, (Vec<u8>, SystemTime)> {
    (first..=last)
        .map(|n| {
            let path = dir.join(format!("frame-{n:05}.png"));
            let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            (n, (bytes, std::fs::metadata(&path).unwrap().modified().unwrap()))
        })
        .collect()
}

#[test]
fn a_farm_job_survives_a_failed_chunk_and_resumes_only_it() {
    require_root_and_slurm();
    let dir = out_dir("farm");
    let t0 = Instant::now();
    let cluster = Cluster::start(&dir.join("slurm"));
    let at = |what: &str| eprintln!("farm test: {:>5.1} s  {what}", t0.elapsed().as_secs_f64());
    at("cluster up");
    let job = dir.join("job");
    let log = dir.join("renders.log");
    let plan = run_ok(
        cluster
            .lookdev()
            .args(["farm", "plan", "--sequence"])
            .arg(repo(SEQUENCE))
            .args(["--frames", &format!("{}..{}", FRAMES.0, FRAMES.1), "--chunk-size", "4", "--size", "128x72"])
            .arg("--out")
            .arg(&job),
    );
    assert!(plan.contains("in 3 chunks"), "{plan}");
    let submit = run_ok(
        cluster
            .lookdev()
            .args(["farm", "submit"])
            .arg(&job)
            .env("LOOKDEV_FARM_FAIL_CHUNK", "1")
            .env("LOOKDEV_RENDER_LOG", &log),
    );
    at(submit.trim());
    let report = wait_for_queue(&cluster, &job, Duration::from_secs(120));
    at("first attempt ended");
    eprintln!("{report}");
    assert_eq!(chunk_states(&report), ["done", "failed", "done"], "{report}");
    let failed = report.lines().find(|l| l.contains("failed ")).unwrap();
    let job_id: String = submit.split("Slurm job ").nth(1).unwrap().chars().take_while(char::is_ascii_digit).collect();
    let chunk_log = job.join("logs").join(format!("{job_id}_1.log"));
    assert!(failed.contains(&chunk_log.display().to_string()), "the failed chunk's log is named: {failed}");
    let log_text = std::fs::read_to_string(&chunk_log).unwrap();
    assert!(log_text.contains("chunk 1 failed on purpose"), "{log_text}");
    assert!(report.contains("9 of 12 frames done"), "chunk 1 wrote its first frame before it failed: {report}");
    let frames_dir = job.join("frames");
    let before: BTreeMap<u32, SystemTime> = frames_of(&frames_dir, (44, 47))
        .into_iter()
        .chain(frames_of(&frames_dir, (52, 55)))
        .map(|(n, (_, mtime))| (n, mtime))
        .collect();

    let resume = run_ok(cluster.lookdev().args(["farm", "resume"]).arg(&job).env("LOOKDEV_RENDER_LOG", &log));
    at(resume.trim());
    assert!(resume.starts_with("resubmitted chunk 1 of "), "{resume}");
    let report = wait_for_queue(&cluster, &job, Duration::from_secs(120));
    at("resumed chunk ended");
    eprintln!("{report}");
    assert_eq!(chunk_states(&report), ["done", "done", "done"], "{report}");
    assert!(report.ends_with("12 of 12 frames done: the job is complete\n"), "{report}");

    let local = dir.join("local");
    run_ok(
        lookdev()
            .args(["render", "--sequence"])
            .arg(repo(SEQUENCE))
            .args(["--frames", &format!("{}..{}", FRAMES.0, FRAMES.1), "--size", "128x72", "--out"])
            .arg(&local),
    );
    let farm = frames_of(&frames_dir, FRAMES);
    for (n, (bytes, _)) in frames_of(&local, FRAMES) {
        assert!(farm[&n].0 == bytes, "frame {n} of the farm differs from the local render's");
    }
    for (n, mtime) in &before {
        assert_eq!(farm[n].1, *mtime, "frame {n} (chunk 0 or 2) was rendered again");
    }
    let mut renders: Vec<u32> =
        std::fs::read_to_string(&log).unwrap().lines().map(|l| l.trim().parse().unwrap()).collect();
    renders.sort_unstable();
    assert_eq!(renders, (FRAMES.0..=FRAMES.1).collect::<Vec<_>>(), "every frame rendered once across the attempts");
    at("frames equal to the local render's, chunks 0 and 2 untouched");
    let conf = cluster.conf.clone();
    drop(cluster);
    at("cluster stopped");
    let err = run_err(lookdev().args(["farm", "cancel"]).arg(&job).env("SLURM_CONF", &conf));
    assert!(err.contains("Slurm's controller is not reachable"), "{err}");
    at("a stopped controller is one sentence");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn farm_commands_without_slurm_are_one_sentence() {
    let dir = out_dir("farm-no-slurm");
    let job = dir.join("job");
    run_ok(
        lookdev()
            .args(["farm", "plan", "--shot"])
            .arg(repo("presets/story-side-push.shot.ron"))
            .args(["--frames", "0..5", "--chunk-size", "2", "--size", "64x36", "--out"])
            .arg(&job),
    );
    let without_slurm = |verb: &str| {
        let mut cmd = lookdev();
        cmd.args(["farm", verb]).arg(&job).env("PATH", "/nonexistent");
        cmd
    };
    // Nothing submitted: status and cancel need no Slurm.
    let report = run_ok(&mut without_slurm("status"));
    assert_eq!(chunk_states(&report), ["not submitted"; 3], "{report}");
    assert!(run_ok(&mut without_slurm("cancel")).starts_with("nothing to cancel"));
    for verb in ["submit", "resume"] {
        let err = run_err(&mut without_slurm(verb));
        assert!(err.contains("Slurm is not installed here: `sbatch` is not on the PATH"), "{verb}: {err}");
    }
    // Once submitted, they ask squeue.
    std::fs::write(job.join("slurm-jobs.ron"), "(jobs: [(job_id: 7, chunks: [0, 1, 2])])").unwrap();
    for verb in ["status", "cancel"] {
        let err = run_err(&mut without_slurm(verb));
        assert!(err.contains("Slurm is not installed here: `squeue` is not on the PATH"), "{verb}: {err}");
    }
    assert!(run_err(&mut without_slurm("submit")).contains("was submitted already (Slurm job 7)"));
    let err = run_err(
        lookdev()
            .args(["farm", "plan", "--shot"])
            .arg(repo("presets/story-side-push.shot.ron"))
            .args(["--frames", "0..5", "--out"])
            .arg(&job),
    );
    assert!(err.contains("already holds a planned job"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
