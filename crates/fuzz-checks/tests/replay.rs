//! Replays the kept, minimized fuzz corpora (`fuzz/kept/TARGET/*`) and a few hand-made seeds through the
//! same properties the fuzz targets check.
use std::path::Path;

type Check = fn(&[u8]);

const TARGETS: [(&str, Check); 5] = [
    ("euler", dual_euler_fuzz_checks::euler),
    ("davenport", dual_euler_fuzz_checks::davenport),
    ("screw", dual_euler_fuzz_checks::screw),
    ("three_c", dual_euler_fuzz_checks::three_c),
    ("protocol", dual_euler_fuzz_checks::protocol),
];

#[test]
fn kept_corpora_replay() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/kept");
    for (name, check) in TARGETS {
        // Every target has a kept corpus: a moved or emptied folder fails, it is not skipped.
        let n = replay_dir(&root.join(name), check);
        assert!(n >= 100, "{name}: only {n} kept inputs replayed");
        println!("{name}: replayed {n} corpus inputs");
    }
}

#[test]
fn seeds() {
    let mut seeds: Vec<Vec<u8>> = vec![vec![], vec![0; 7], vec![255; 300]];
    // Deterministic pseudo-random byte strings of several lengths.
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    for len in [16, 64, 200, 400] {
        for _ in 0..200 {
            let v = (0..len)
                .map(|_| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    x as u8
                })
                .collect();
            seeds.push(v);
        }
    }
    for s in &seeds {
        for (_, check) in TARGETS {
            check(s);
        }
    }
    for line in [
        "",
        "{}",
        "null",
        r#"{"op": "euler", "convention": "ZXZ", "rotation": [[1e308, 0, 0], [0, 1, 0], [0, 0, 1]]}"#,
        r#"{"op": "screw", "lines": [{"direction": [0,0,1], "point": [1e300,0,0]}, {"direction": [1,0,0], "point": [0,1,0]}, {"direction": [0,1,1], "point": [1,0,0]}], "transform": [[1,0,0,1e300],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}"#,
    ] {
        dual_euler_fuzz_checks::protocol(line.as_bytes());
    }
}

#[test]
fn regressions_replay() {
    // Inputs that once failed a property, kept after the fix.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions");
    for (name, check) in TARGETS {
        let n = replay_dir(&root.join(name), check);
        // The targets with findings so far; the others have no folder.
        if matches!(name, "davenport" | "screw" | "three_c") {
            assert!(n > 0, "{name}: no regression replayed");
        }
    }
}

/// Runs `check` on every file of `dir` (none if it does not exist); returns how many.
fn replay_dir(dir: &Path, check: Check) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut n = 0;
    for e in entries.flatten() {
        check(&std::fs::read(e.path()).unwrap());
        n += 1;
    }
    n
}
