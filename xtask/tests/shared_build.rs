//! `cargo xtask` and the Python extension's build (`cargo rustc -p vs-python`, run by maturin)
//! must compile every shared dependency with the features `cargo test --workspace` gives it;
//! otherwise each compiles its own copy of the tree (minutes on a fresh checkout). The
//! features come from `crates/vs-workspace-hack`; this test fails, naming the crate and both
//! feature sets, when a dependency change makes them differ.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// Every package of `cargo tree ARGS` with the union of its features per package line.
fn features(args: &[&str]) -> BTreeMap<String, BTreeSet<String>> {
    let output = Command::new(env!("CARGO"))
        .arg("tree")
        .args(args)
        .args(["--locked", "--prefix", "none", "--format", "{p}|{f}"])
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .expect("cargo tree runs");
    assert!(
        output.status.success(),
        "cargo tree {args:?} failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let mut map: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for line in String::from_utf8_lossy(&output.stdout).lines() {
        let line = line.trim_end_matches(" (*)");
        let Some((package, features)) = line.split_once('|') else {
            continue;
        };
        let package = package.trim_end_matches(" (*)").to_owned();
        let entry = map.entry(package).or_default();
        entry.extend(
            features
                .trim_end_matches(" (*)")
                .split(',')
                .filter(|f| !f.is_empty())
                .map(str::to_owned),
        );
    }
    map
}

#[test]
fn xtask_and_the_python_build_share_the_workspace_features() {
    let workspace = features(&["--workspace", "-e", "normal,build,dev"]);
    let mut differences = Vec::new();
    for member in ["xtask", "vs-python"] {
        let alone = features(&["-p", member, "-e", "normal,build"]);
        assert!(alone.len() > 10, "cargo tree -p {member} listed too little");
        for (package, set) in &alone {
            // The workspace's own crates differ by design (vs-python's `extension-module`
            // is maturin's); only third-party crates must agree.
            if package.contains(" (/") {
                continue;
            }
            let whole = workspace.get(package);
            if whole != Some(set) {
                differences.push(format!(
                    "{member}: {package} has {set:?} alone, {whole:?} in the workspace build"
                ));
            }
        }
    }
    assert!(
        differences.is_empty(),
        "add the missing features to crates/vs-workspace-hack:\n{}",
        differences.join("\n")
    );
}
