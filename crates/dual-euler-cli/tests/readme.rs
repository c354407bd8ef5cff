//! Every `dual-euler` command of the README's shell blocks runs as written and exits 0: from a
//! temporary directory with the repository's `crates/` and `docs/` linked in (the files the
//! commands name ship there; what they write lands in the temporary directory), `HOME` a
//! temporary directory too (the completion lines), the tool under test first on `PATH`.
//! `man -l -` (a pager) is left out.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The README's shell commands that call the tool, continuation lines joined.
fn readme_commands() -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("README.md")).expect("README.md");
    let mut commands = Vec::new();
    let mut in_block = false;
    let mut pending = String::new();
    for line in text.lines() {
        if line.starts_with("```") {
            in_block = line.trim() == "```bash";
            continue;
        }
        if !in_block {
            continue;
        }
        let (body, more) = match line.strip_suffix('\\') {
            Some(b) => (b, true),
            None => (line, false),
        };
        pending.push_str(body.trim());
        pending.push(' ');
        if !more {
            let command = pending.trim().to_string();
            pending.clear();
            if command.contains("dual-euler ") && !command.starts_with("cargo ") {
                commands.push(command);
            }
        }
    }
    commands
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dual-euler-readme-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn readme_commands_run_as_written() {
    let commands = readme_commands();
    assert!(commands.len() >= 15, "{commands:?}");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap();
    let work = temp_dir("work");
    let home = temp_dir("home");
    #[cfg(unix)]
    for d in ["crates", "docs"] {
        std::os::unix::fs::symlink(root.join(d), work.join(d)).unwrap();
    }
    for d in [
        ".local/share/bash-completion/completions",
        ".zfunc",
        ".config/fish/completions",
    ] {
        std::fs::create_dir_all(home.join(d)).unwrap();
    }
    let bin = Path::new(env!("CARGO_BIN_EXE_dual-euler"));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut ran = 0;
    for command in &commands {
        if command.contains("| man ") {
            continue;
        }
        let out = Command::new("sh")
            .arg("-c")
            .arg(command)
            .current_dir(&work)
            .env("PATH", &path)
            .env("HOME", &home)
            .output()
            .expect("sh");
        assert!(
            out.status.success(),
            "{command}\nstdout: {}\nstderr: {}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        ran += 1;
    }
    assert!(work.join("angles.svg").exists() && work.join("one.svg").exists());
    eprintln!("{ran} README commands ran");
    let _ = std::fs::remove_dir_all(&work);
    let _ = std::fs::remove_dir_all(&home);
}
