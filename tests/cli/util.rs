//! Running the binary.

use std::path::PathBuf;
use std::process::Command;

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Output of one run of `dyad`.
pub struct Run {
    /// Exit code.
    pub code: i32,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

/// Runs `dyad ARGS…` in the repository root.
pub fn dyad(args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_dyad"))
        .args(args)
        .current_dir(repo())
        .output()
        .unwrap();
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Every shipped scenario, as paths relative to the repository root.
pub fn shipped() -> Vec<String> {
    dyad::dsl::load::scenario_files(&repo().join("scenarios"))
        .into_iter()
        .map(|p| p.strip_prefix(repo()).unwrap().display().to_string())
        .collect()
}

/// A fresh temporary folder named after the test.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dyad-cli-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Lowercase hex SHA-256 of some bytes.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}
