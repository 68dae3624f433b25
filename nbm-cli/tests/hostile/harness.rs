//! Runs `nbm` as a child under limits and reads how it ended.

use std::io::Read;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Every case must end within this.
pub const WALL_LIMIT: Duration = Duration::from_secs(10);
/// The address space a case may take, KiB: far above what any case needs, far below the machine.
const MEMORY_LIMIT_KIB: u64 = 4 << 20;

/// How one run of `nbm` ended.
#[derive(Debug)]
pub struct Run {
    /// The exit status, or `None` when a signal ended it.
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    pub elapsed: Duration,
}

/// The `nbm` binary with `args`, its memory limited, not yet started.
pub fn command(args: &[&str]) -> Command {
    let mut command = Command::new("sh");
    command
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_LIMIT_KIB} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_nbm"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    command
}

/// Runs `nbm args` to its end or to [`WALL_LIMIT`], when it is killed and the test fails.
pub fn nbm(args: &[&str]) -> Run {
    let child = command(args).spawn().expect("sh runs");
    wait(child, args)
}

/// Waits for a started child under [`WALL_LIMIT`], reading its output.
pub fn wait(mut child: Child, args: &[&str]) -> Run {
    let start = Instant::now();
    let mut stdout = child.stdout.take().expect("piped stdout");
    let mut stderr = child.stderr.take().expect("piped stderr");
    // Read on threads so that a child filling a pipe cannot block.
    let out = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = stdout.read_to_string(&mut text);
        text
    });
    let err = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = stderr.read_to_string(&mut text);
        text
    });
    let status = loop {
        if let Some(status) = child.try_wait().expect("the child can be waited for") {
            break status;
        }
        if start.elapsed() > WALL_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("nbm {} ran past {WALL_LIMIT:?}", args.join(" "));
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    Run {
        code: status.code(),
        stdout: out.join().expect("stdout read"),
        stderr: err.join().expect("stderr read"),
        elapsed: start.elapsed(),
    }
}

impl Run {
    fn no_panic(&self) {
        assert!(
            !self.stderr.contains("panicked") && !self.stderr.contains("RUST_BACKTRACE"),
            "panicked: {}",
            self.stderr
        );
    }

    /// Rejected input: exit 2 and one line on stderr containing `reason`.
    pub fn rejected(&self, reason: &str) {
        self.no_panic();
        assert_eq!(self.code, Some(2), "{self:?}");
        assert_eq!(self.stderr.trim_end().lines().count(), 1, "{self:?}");
        assert!(self.stderr.contains(reason), "{reason:?} not in {:?}", self.stderr);
    }

    /// A valid run that failed: exit 1 and a message containing `reason`.
    pub fn failed(&self, reason: &str) {
        self.no_panic();
        assert_eq!(self.code, Some(1), "{self:?}");
        assert!(self.stderr.contains(reason), "{reason:?} not in {:?}", self.stderr);
    }
}

/// A fresh folder for one case.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("nbm-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// Writes a descriptor into a fresh folder and returns its path.
pub fn descriptor(name: &str, text: impl AsRef<[u8]>) -> String {
    let path = scratch(name).join("model.yaml");
    std::fs::write(&path, text).expect("the descriptor is written");
    path.to_str().expect("a UTF-8 path").to_string()
}

/// An example model, as a path.
pub fn example(name: &str) -> String {
    format!("{}/../examples/models/{name}.yaml", env!("CARGO_MANIFEST_DIR"))
}
