"""A one-node Slurm cluster in a temporary folder, from Debian's packages (munge, slurmctld, slurmd;
ci/install-deps installs them), for test_real_slurm.py.

    with SlurmCluster(folder) as c:      # munge key, slurm.conf, munged, slurmctld, slurmd started
        subprocess.run(cmd, env=c.env()) # SLURM_CONF points the Slurm commands at it
        c.restart_slurmd()
Everything lives in the folder: the munge key (1024 random bytes, mode 0400) and socket, slurm.conf
(this machine's CPUs and memory as `slurmd -C` reports them, one partition, no accounting storage,
proctrack/linuxproc, task/none, SlurmUser root, free TCP ports), the state, spool and log folders.
On leaving (also on failure) it cancels the cluster's jobs and stops exactly the daemons it started
(by their process ids: they run in the foreground as its children). Needs root (slurmd runs jobs as
their user, munged and slurmctld as root here); missing() says what is missing instead."""
from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from pathlib import Path

DAEMONS = ("munged", "slurmctld", "slurmd")
CLIENTS = ("sbatch", "scontrol", "squeue", "scancel", "sinfo")
# MinJobAge (s): how long the controller remembers an ended job. Short, so that the campaign's
# status queries also meet jobs the controller has forgotten (then the job's exit record answers).
MIN_JOB_AGE = 10


def missing() -> str | None:
    """Why a real cluster cannot be started here, or None."""
    if os.geteuid() != 0:
        return "not root (slurmd runs each job as its submitting user, and munged/slurmctld/slurmd need root here)"
    absent = [p for p in DAEMONS + CLIENTS
              if not shutil.which(p) and not Path("/usr/sbin", p).is_file()]
    if absent:
        return f"{', '.join(absent)} not installed (Debian packages munge, slurmctld, slurmd, slurm-client: ci/install-deps)"
    return None


def _exe(name: str) -> str:
    return shutil.which(name) or str(Path("/usr/sbin", name))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class SlurmCluster:
    """root: the cluster's folder; None: a new one under /tmp, removed on leaving (munged wants
    every folder above its socket open to all users, which a test's private temporary folder is not)."""

    def __init__(self, root: Path | None = None):
        self.owned = root is None
        self.root = Path(tempfile.mkdtemp(prefix="lbde-slurm-", dir="/tmp") if root is None else root).resolve()
        self.procs: dict[str, subprocess.Popen] = {}
        self.conf = self.root / "slurm.conf"

    # -------------------------------------------------------------- set-up
    def env(self, base: dict | None = None) -> dict:
        return dict(os.environ if base is None else base, SLURM_CONF=str(self.conf))

    def _write_config(self) -> None:
        r = self.root
        for d in ("munge", "run", "state", "spool", "log"):
            (r / d).mkdir(parents=True, exist_ok=True)
        # munged: its key private, its socket's folders reachable by every user (munged checks both)
        os.chmod(r, 0o755)
        os.chmod(r / "munge", 0o700)
        os.chmod(r / "run", 0o755)
        key = r / "munge" / "munge.key"
        key.write_bytes(os.urandom(1024))
        os.chmod(key, 0o400)
        node = subprocess.run([_exe("slurmd"), "-C"], capture_output=True, text=True, check=True).stdout.splitlines()[0]
        name = node.split()[0].split("=", 1)[1]
        self.node = name
        conf = f"""# one-node test cluster (validation/het/workflow/tests/slurm_cluster.py)
ClusterName=lbdetest
SlurmctldHost={name}(127.0.0.1)
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={r / 'run' / 'munge.socket'}
SlurmUser=root
SlurmdUser=root
StateSaveLocation={r / 'state'}
SlurmdSpoolDir={r / 'spool'}
SlurmctldPidFile={r / 'run' / 'slurmctld.pid'}
SlurmdPidFile={r / 'run' / 'slurmd.pid'}
SlurmctldLogFile={r / 'log' / 'slurmctld.log'}
SlurmdLogFile={r / 'log' / 'slurmd.log'}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
MinJobAge={MIN_JOB_AGE}
KillWait=10
{node} NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes={name} Default=YES MaxTime=INFINITE State=UP
"""
        self.conf.write_text(conf)

    def _start(self, name: str, cmd: list) -> None:
        log = open(self.root / "log" / f"{name}.stdout", "a")
        self.procs[name] = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=self.env(),
                                            start_new_session=True)

    def _munged(self) -> None:
        r = self.root
        self._start("munged", [_exe("munged"), "--foreground", f"--key-file={r / 'munge' / 'munge.key'}",
                               f"--socket={r / 'run' / 'munge.socket'}", f"--pid-file={r / 'run' / 'munged.pid'}",
                               f"--log-file={r / 'log' / 'munged.log'}", f"--seed-file={r / 'munge' / 'munged.seed'}"])
        self._wait(lambda: (r / "run" / "munge.socket").exists(), "munged's socket", 30)

    def start_slurmd(self) -> None:
        self._start("slurmd", [_exe("slurmd"), "-D", "-f", str(self.conf)])

    def __enter__(self):
        try:
            self._write_config()
            self._munged()
            self._start("slurmctld", [_exe("slurmctld"), "-D", "-i", "-f", str(self.conf)])
            self._wait(lambda: "UP" in self.cmd("scontrol", "ping"), "slurmctld answering", 60)
            self.start_slurmd()
            self.wait_idle()
        except BaseException as e:
            logs = self.logs()
            self.stop()
            if self.owned:
                shutil.rmtree(self.root, ignore_errors=True)
            if isinstance(e, (TimeoutError, subprocess.CalledProcessError)):
                raise RuntimeError(f"slurm_cluster: the cluster did not start ({e}):\n{logs}") from e
            raise
        return self

    def __exit__(self, *exc):
        self.stop()
        if self.owned:
            shutil.rmtree(self.root, ignore_errors=True)
        return False

    # -------------------------------------------------------------- use
    def cmd(self, *args, check=False) -> str:
        r = subprocess.run(list(args), capture_output=True, text=True, env=self.env(), timeout=60)
        if check and r.returncode != 0:
            raise RuntimeError(f"{' '.join(args)}: {r.stderr.strip()}")
        return r.stdout + r.stderr

    def wait_idle(self, timeout: float = 90) -> None:
        """Until the node has registered and takes jobs."""
        self._wait(lambda: self.cmd("sinfo", "-h", "-n", self.node, "-o", "%T").strip() in ("idle", "mixed", "allocated"),
                   "the node idle in sinfo", timeout)

    def jobs(self) -> list[dict]:
        """The controller's jobs: id, name, state."""
        out = self.cmd("squeue", "-h", "-o", "%i|%j|%T")
        return [dict(zip(("id", "name", "state"), ln.split("|"))) for ln in out.splitlines() if ln.count("|") == 2]

    def restart_slurmd(self) -> None:
        """slurmd stopped (SIGTERM) and started again; the jobs' slurmstepd processes keep running."""
        p = self.procs.pop("slurmd")
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=60)
        self.start_slurmd()
        self.wait_idle()

    def logs(self) -> str:
        out = []
        for f in sorted((self.root / "log").glob("*")):
            out.append(f"--- {f.name}\n" + "\n".join(f.read_text(errors="replace").splitlines()[-15:]))
        return "\n".join(out)

    def stop(self) -> None:
        """Cancels the cluster's jobs, then stops the daemons this object started (only those)."""
        if "slurmctld" in self.procs and self.procs["slurmctld"].poll() is None:
            ids = [j["id"] for j in self.jobs()]
            if ids:
                self.cmd("scancel", *ids)
                try:
                    self._wait(lambda: not self.jobs(), "the cancelled jobs to end", 60)
                except TimeoutError:
                    pass
        for name in ("slurmd", "slurmctld", "munged"):
            p = self.procs.pop(name, None)
            if p is None or p.poll() is not None:
                continue
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=30)

    def _wait(self, cond, what: str, timeout: float) -> None:
        t0 = time.time()
        while not cond():
            dead = [n for n, p in self.procs.items() if p.poll() is not None]
            if dead:
                raise TimeoutError(f"{', '.join(dead)} exited (status {self.procs[dead[0]].returncode}) before {what}")
            if time.time() - t0 > timeout:
                raise TimeoutError(f"no {what} after {timeout:.0f} s")
            time.sleep(0.2)
