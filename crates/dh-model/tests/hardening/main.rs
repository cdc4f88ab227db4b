//! Hardening of the loader (issue 11): valid inertias that were refused, robot files that were
//! read forever, byte-order marks; and of round 3 (issue 28): deep, slow and huge URDFs, names,
//! files without an extension, TOML output. Each test feeds the input that broke.

mod principal_moments;
mod robot_files;
mod round3;

use dh_model::{ModelError, Robot};

/// SplitMix64 (Steele et al. 2014): a seeded stream, here rather than dh-model's public one so
/// that these tests do not depend on the crate's test helpers.
#[derive(Debug)]
pub struct Rng(u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A robot file with one revolute joint carrying `inertia` (rows, written exactly), TOML or JSON.
pub fn robot_text(json: bool, inertia: &[[f64; 3]; 3]) -> String {
    let rows = inertia.map(|r| format!("[{:?}, {:?}, {:?}]", r[0], r[1], r[2])).join(", ");
    if json {
        format!(
            "{{\n  \"name\": \"one-link\",\n  \"joints\": [{{ \"a\": 1.0, \"mass\": 2.0, \"inertia\": [{rows}] }}]\n}}\n"
        )
    } else {
        format!("name = \"one-link\"\n[[joints]]\na = 1.0\nmass = 2.0\ninertia = [{rows}]\n")
    }
}

/// A fresh empty directory for this test's files, removed by the caller.
pub fn temp_dir(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("dh-model-hardening-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Loads a robot file in another thread and fails (instead of hanging) if that takes over 10 s.
pub fn load_within_10s(path: &std::path::Path) -> Result<Robot, ModelError> {
    let (send, receive) = std::sync::mpsc::channel();
    let p = path.to_path_buf();
    std::thread::spawn(move || {
        // the receiver is gone only after a timeout, which has already failed the test
        let _ = send.send(Robot::from_file(&p));
    });
    receive
        .recv_timeout(std::time::Duration::from_secs(10))
        .unwrap_or_else(|_| panic!("loading {} did not end within 10 s", path.display()))
}
