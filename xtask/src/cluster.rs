//! `cargo xtask cluster-test`: a single-node Slurm on this machine (munge, slurmctld and
//! slurmd on localhost, configured here, as root), the repository's array script
//! (scripts/slurm/table3.sbatch) submitted over the shards of a small batch, the merged
//! records checked against a single run's, a failed shard resumed, and everything it started
//! stopped again.

use crate::records::{ShardJob, plan, ppide_binary};
use crate::{TaskError, at, spawn};
use ppide_records::{BenchSetup, merge, outcome_fields};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Where the test's Slurm lives (removed at the start of each run, kept after it to inspect).
pub const WORK_DIR: &str = "target/cluster-test";
/// The array script it submits.
pub const SBATCH_SCRIPT: &str = "scripts/slurm/table3.sbatch";
/// Shards of the test's batch: the array's tasks.
pub const SHARDS: u64 = 4;
/// How long the test waits for the node to come up.
pub const NODE_TIMEOUT: Duration = Duration::from_secs(60);

/// The test's batch: small scenes, both round planners, noisy sensing and the reference's
/// verdicts, so that each line depends on everything a shard could get wrong.
pub fn batch() -> BenchSetup {
    let mut s = BenchSetup::new(4, 14, 8);
    s.predictor = "ar".to_string();
    s.sensor_noise = 0.05;
    s.reference = true;
    s
}

/// The daemons it started, stopped when dropped (also when the test fails).
struct Daemons {
    children: Vec<Child>,
    munged_pid: Option<PathBuf>,
}

impl Drop for Daemons {
    fn drop(&mut self) {
        for c in &mut self.children {
            let _ = Command::new("kill").arg(c.id().to_string()).status();
            let _ = c.wait();
        }
        if let Some(pidfile) = &self.munged_pid {
            if let Ok(pid) = std::fs::read_to_string(pidfile) {
                let _ = Command::new("kill").arg(pid.trim()).status();
                // munged is not our child: wait (a little) until it has gone.
                let gone = || {
                    !Command::new("kill")
                        .args(["-0", pid.trim()])
                        .stderr(Stdio::null())
                        .status()
                        .is_ok_and(|s| s.success())
                };
                let clock = Instant::now();
                while !gone() && clock.elapsed() < Duration::from_secs(5) {
                    std::thread::sleep(Duration::from_millis(100));
                }
            }
        }
    }
}

fn run(cmd: &mut Command, what: &str) -> Result<String, TaskError> {
    let out = cmd.output().map_err(spawn(what))?;
    if !out.status.success() {
        return Err(format!(
            "{what} failed: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
        .into());
    }
    Ok(String::from_utf8_lossy(&out.stdout).to_string())
}

/// The slurm.conf of a one-node cluster on localhost, everything under `work`.
fn slurm_conf(work: &Path) -> String {
    let w = work.display();
    format!(
        "ClusterName=ppidetest\nSlurmctldHost=localhost\nSlurmctldPort=16817\nSlurmdPort=16818\n\
         SlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\nAuthInfo=socket={w}/munge.socket\n\
         CredType=cred/munge\nStateSaveLocation={w}/state\nSlurmdSpoolDir={w}/spool\n\
         SlurmctldPidFile={w}/slurmctld.pid\nSlurmdPidFile={w}/slurmd.pid\n\
         SlurmctldLogFile={w}/slurmctld.log\nSlurmdLogFile={w}/slurmd.log\n\
         ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nSelectType=select/cons_tres\n\
         SelectTypeParameters=CR_CPU\nSchedulerType=sched/builtin\nReturnToService=2\n\
         MpiDefault=none\nJobAcctGatherType=jobacct_gather/none\n\
         AccountingStorageType=accounting_storage/none\n\
         NodeName=ppidenode NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=2 State=UNKNOWN\n\
         PartitionName=test Nodes=ppidenode Default=YES MaxTime=INFINITE State=UP\n"
    )
}

/// Starts munge, slurmctld and slurmd, and waits until the node is idle.
fn start(work: &Path, conf: &Path) -> Result<Daemons, TaskError> {
    for d in ["state", "spool"] {
        std::fs::create_dir_all(work.join(d)).map_err(at(&d))?;
    }
    std::fs::write(conf, slurm_conf(work)).map_err(at("slurm.conf"))?;
    let key = work.join("munge.key");
    run(
        Command::new("mungekey")
            .arg("--create")
            .arg(format!("--keyfile={}", key.display())),
        "mungekey",
    )?;
    let w = work.display();
    run(
        Command::new("munged").args([
            "--force".to_string(),
            format!("--key-file={}", key.display()),
            format!("--socket={w}/munge.socket"),
            format!("--pid-file={w}/munged.pid"),
            format!("--log-file={w}/munged.log"),
            format!("--seed-file={w}/munged.seed"),
        ]),
        "munged",
    )?;
    let mut daemons = Daemons {
        children: Vec::new(),
        munged_pid: Some(work.join("munged.pid")),
    };
    for (bin, args) in [
        ("slurmctld", &["-D"][..]),
        ("slurmd", &["-D", "-N", "ppidenode"][..]),
    ] {
        let log =
            std::fs::File::create(work.join(format!("{bin}.out"))).map_err(|e| e.to_string())?;
        let child = Command::new(bin)
            .args(args)
            .env("SLURM_CONF", conf)
            .stdout(log.try_clone().map_err(|e| e.to_string())?)
            .stderr(log)
            .stdin(Stdio::null())
            .spawn()
            .map_err(spawn(&bin))?;
        daemons.children.push(child);
    }
    let clock = Instant::now();
    loop {
        let state = Command::new("sinfo")
            .args(["-h", "-o", "%T"])
            .env("SLURM_CONF", conf)
            .output()
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
            .unwrap_or_default();
        if state == "idle" {
            return Ok(daemons);
        }
        if clock.elapsed() > NODE_TIMEOUT {
            return Err(format!(
                "the node is `{state}`, not idle, after {NODE_TIMEOUT:?} (logs in {w})"
            )
            .into());
        }
        std::thread::sleep(Duration::from_millis(250));
    }
}

/// Submits the array script over the plan and waits for every task.
fn submit(root: &Path, work: &Path, conf: &Path, bin: &Path) -> Result<(), TaskError> {
    run(
        Command::new("sbatch")
            .arg("--wait")
            .arg(format!("--array=1-{SHARDS}"))
            .arg("--export=ALL,PPIDE_PLAN=plan.txt")
            .arg(root.join(SBATCH_SCRIPT))
            .current_dir(work)
            .env("SLURM_CONF", conf)
            .env("PPIDE_BIN", bin),
        "sbatch",
    )
    .map(|_| ())
}

/// The merged shards' lines against the single run's, outcome field by outcome field.
fn compare(jobs: &[ShardJob], single: &Path) -> Result<usize, TaskError> {
    let read = |p: &Path| {
        std::fs::read_to_string(p)
            .map(|t| (p.display().to_string(), t))
            .map_err(at(p.display()))
    };
    let shards = jobs
        .iter()
        .map(|j| read(&j.out))
        .collect::<Result<Vec<_>, _>>()?;
    let merged = merge(&shards)?;
    let whole = merge(&[read(single)?])?;
    if merged.runs.len() != whole.runs.len() {
        return Err(format!(
            "{} runs merged, {} in the single run",
            merged.runs.len(),
            whole.runs.len()
        )
        .into());
    }
    for (a, b) in merged.runs.iter().zip(&whole.runs) {
        if outcome_fields(&a.fields) != outcome_fields(&b.fields) {
            return Err(format!(
                "{} seed {}: the shard's line differs from the single run's:\n{}\n{}",
                a.planner,
                a.key,
                a.line(),
                b.line()
            )
            .into());
        }
    }
    Ok(merged.runs.len())
}

/// `ppide summarize --markdown` of these files.
fn table_rows(bin: &Path, files: &[&Path]) -> Result<String, TaskError> {
    run(
        Command::new(bin)
            .arg("summarize")
            .arg("--markdown")
            .args(files),
        "ppide summarize",
    )
}

/// The whole test; the daemons are stopped whatever happens.
pub fn cluster_test(root: &Path, progress: &dyn Fn(&str)) -> Result<(), TaskError> {
    let clock = Instant::now();
    let bin = ppide_binary(root)?;
    let work = root.join(WORK_DIR);
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).map_err(at(work.display()))?;
    let conf = work.join("slurm.conf");
    let daemons = start(&work, &conf)?;
    progress(&format!(
        "single-node Slurm up in {WORK_DIR} after {:.1} s",
        clock.elapsed().as_secs_f64()
    ));
    let setup = batch();
    let jobs = plan(std::slice::from_ref(&setup), SHARDS, Path::new("shards"));
    let lines: Vec<String> = jobs
        .iter()
        .map(|j| format!("ppide {}", j.args.join(" ")))
        .collect();
    std::fs::write(work.join("plan.txt"), lines.join("\n") + "\n").map_err(|e| e.to_string())?;
    let jobs: Vec<ShardJob> = jobs
        .into_iter()
        .map(|j| ShardJob {
            out: work.join(j.out),
            args: j.args,
        })
        .collect();
    submit(root, &work, &conf, &bin)?;
    progress(&format!(
        "sbatch --array=1-{SHARDS} done after {:.1} s",
        clock.elapsed().as_secs_f64()
    ));
    let single = work.join("single.jsonl");
    let mut args = vec!["bench".to_string()];
    args.extend(setup.args());
    args.extend(["--out".to_string(), single.display().to_string()]);
    run(Command::new(&bin).args(&args), "ppide bench")?;
    let runs = compare(&jobs, &single)?;
    let outs: Vec<&Path> = jobs.iter().map(|j| j.out.as_path()).collect();
    let rows = table_rows(&bin, &outs)?;
    if rows != table_rows(&bin, &[&single])? {
        return Err(
            format!("the merged Table 3 rows differ from the single run's:\n{rows}").into(),
        );
    }
    progress(&format!(
        "{runs} runs of {SHARDS} shards equal the single run's; the rows:\n{rows}"
    ));
    // A failed shard: its file is gone; resubmitting the array remakes only it.
    std::fs::remove_file(&jobs[2].out).map_err(|e| e.to_string())?;
    submit(root, &work, &conf, &bin)?;
    compare(&jobs, &single)?;
    progress(&format!(
        "shard 3 removed and the array resubmitted: remade, equal again; {:.1} s in all",
        clock.elapsed().as_secs_f64()
    ));
    drop(daemons);
    Ok(())
}
