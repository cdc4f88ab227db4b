//! Property test (issue 11, done-when): every subcommand on thousands of seeded random
//! argument vectors — numbers from 1e-320 to 1e308, NaN, ∞, garbage, vectors of random length,
//! flags in random combinations — must end with exit code 0, 1 or 2, never panic, never hang,
//! and with `--json` print JSON that parses and holds only finite numbers (no `null`).
//!
//! The number of cases per subcommand is `SERIALINK_FUZZ_CASES` (default as set per test: 100 to 600); the seed of
//! each subcommand is fixed, so a failure names the argument vector that reproduces it.

use super::*;

/// SplitMix64: a small seeded generator (no dependency, same sequence everywhere).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
}

/// Values that break things: extremes, non-numbers, π spellings, garbage.
const SPECIAL: &[&str] = &[
    "0", "-0", "1", "-1", "0.5", "pi/2", "-pi", "π", "PI/4", "-3*pi/4", "1e300", "-1e300", "1e-300", "1e308", "-1e308",
    "1e-320", "1e154", "1e160", "NaN", "nan", "inf", "-inf", "1e400", "abc", "", "2pi", "1/0", "0x10", " 2 ",
];

/// A random number as text: special, moderate, or anywhere on the log scale.
fn number(rng: &mut Rng) -> String {
    match rng.below(3) {
        0 => rng.pick(SPECIAL).to_string(),
        1 => format!("{}", rng.uniform(-4.0, 4.0)),
        _ => {
            let sign = if rng.chance(0.5) { "-" } else { "" };
            format!("{sign}{:e}", 10f64.powf(rng.uniform(-300.0, 300.0)))
        }
    }
}

/// A moderate number (|x| ≤ 3, now and then up to 1e4 or π), or rarely a value that is
/// refused or overflows at once.
fn tame_number(rng: &mut Rng) -> String {
    match rng.below(20) {
        0 => rng.pick(&["1e300", "NaN", "inf", "abc", "1e308"]).to_string(),
        1 => rng.pick(&["pi", "-π/2", "PI/4", "1e4", "-1e-9", "0"]).to_string(),
        _ => format!("{}", rng.uniform(-3.0, 3.0)),
    }
}

/// A comma-separated vector, usually of length `n`, sometimes of another length (rarely for
/// tame vectors).
fn vector(rng: &mut Rng, n: usize, tame: bool) -> String {
    let len = if rng.chance(if tame { 0.98 } else { 0.85 }) { n } else { rng.below(9) };
    let items: Vec<String> = (0..len).map(|_| if tame { tame_number(rng) } else { number(rng) }).collect();
    items.join(",")
}

/// A vector of tame numbers, or of wild ones with probability `wild`.
fn mixed(rng: &mut Rng, n: usize, wild: f64) -> String {
    let tame = !rng.chance(wild);
    vector(rng, n, tame)
}

/// Gains: one value or one per joint, tame.
fn gains(rng: &mut Rng, n: usize) -> String {
    let len = if rng.chance(0.5) { 1 } else { n };
    vector(rng, len, true)
}

/// A robot name and its joint count (0 for names that do not load, picked only when `wild`).
fn robot(rng: &mut Rng, wild: bool) -> (&'static str, usize) {
    const ROBOTS: &[(&str, usize)] = &[
        ("planar1", 1),
        ("planar2", 2),
        ("planar3", 3),
        ("planar7", 7),
        ("planar20", 20),
        ("puma560", 6),
        ("stanford", 6),
        ("panda", 7),
        ("pendulum1", 1),
        ("pendulum3", 3),
        ("nosuch", 0),
        ("planar0", 0),
        ("planar99999999999999999999", 0),
        ("missing/robot.toml", 0),
    ];
    let valid = ROBOTS.iter().filter(|r| r.1 > 0).count();
    ROBOTS[rng.below(if wild { ROBOTS.len() } else { valid })]
}

/// One random argument vector for `command`: a third of them wild (any robot name, numbers
/// from anywhere, any length), the rest mostly valid so that the commands run and print.
fn args_for(command: &str, rng: &mut Rng) -> Vec<String> {
    let wild = rng.chance(0.35);
    let w = if wild { 1.0 } else { 0.05 };
    let (name, n) = robot(rng, wild);
    let n = if n == 0 { 3 } else { n };
    let mut a: Vec<String> = vec![command.into(), name.into()];
    let flag = |a: &mut Vec<String>, f: &str, v: String| {
        a.push(f.into());
        a.push(v);
    };
    match command {
        "info" => {}
        "fk" => {
            if rng.chance(0.97) {
                flag(&mut a, "--q", mixed(rng, n, w));
            }
            if rng.chance(0.3) {
                let frames: &[&str] = if wild { &["world", "ee", "tool"] } else { &["world", "ee"] };
                flag(&mut a, "--frame", rng.pick(frames).into());
            }
            if rng.chance(0.3) {
                a.push("--frames".into());
            }
        }
        "dynamics" => {
            for f in ["--q", "--qd", "--qdd"] {
                if rng.chance(0.99) {
                    flag(&mut a, f, mixed(rng, n, w));
                }
            }
            if rng.chance(0.5) {
                flag(&mut a, "--tau", mixed(rng, n, w));
            }
        }
        "ik" => {
            let targets = if wild { 1 + usize::from(rng.chance(0.1)) - usize::from(rng.chance(0.1)) } else { 1 };
            for _ in 0..targets {
                match rng.below(3) {
                    0 => flag(&mut a, "--position", mixed(rng, 3, w)),
                    1 => flag(&mut a, "--planar", mixed(rng, 3, w)),
                    _ => flag(&mut a, "--target-q", mixed(rng, n, w)),
                }
            }
            if rng.chance(0.15) {
                flag(&mut a, "--rpy", mixed(rng, 3, w));
            }
            if rng.chance(0.4) {
                flag(&mut a, "--q0", mixed(rng, n, w));
            }
            if rng.chance(0.3) {
                flag(&mut a, "--q-des", mixed(rng, n, w));
            }
            if rng.chance(0.2) {
                a.push("--no-secondary".into());
            }
            if rng.chance(0.4) {
                let presets: &[&str] = if wild { &["seed", "precise", "fast"] } else { &["seed", "precise"] };
                flag(&mut a, "--preset", rng.pick(presets).into());
            }
        }
        "simulate" => {
            // step counts stay small (≤ 100) or are refused at once: --duration and --dt come
            // from sets whose combinations never ask for a long run
            let (durations, dts): (&[&str], &[&str]) = if wild {
                (
                    &["0.1", "0.25", "0.5", "1e300", "1e-300", "0", "-1", "NaN", "inf"],
                    &["0.005", "0.01", "0.05", "0.1", "1e-320", "1e-300", "0", "-0.1", "NaN"],
                )
            } else {
                (&["0.1", "0.25", "0.5"], &["0.005", "0.01", "0.05", "0.1"])
            };
            let (duration, dt) = (rng.pick(durations), rng.pick(dts));
            flag(&mut a, "--duration", duration.into());
            flag(&mut a, "--dt", dt.into());
            let integrator = rng.pick(if wild {
                &["euler", "semi-implicit", "rk4", "dopri5", "leapfrog"]
            } else {
                &["euler", "semi-implicit", "rk4", "dopri5"]
            });
            if rng.chance(0.7) {
                flag(&mut a, "--integrator", integrator.into());
            }
            // the adaptive integrator gets moderate inputs: fast motion makes its steps tiny
            let w = if integrator == "dopri5" { 0.0 } else { w };
            if rng.chance(0.4) {
                flag(&mut a, "--q0", mixed(rng, n, w));
            }
            if rng.chance(0.4) {
                flag(&mut a, "--qd0", mixed(rng, n, w));
            }
            if rng.chance(0.7) {
                let law = rng.pick(if wild {
                    &["zero", "constant=", "pd=", "computed-torque=", "spin", "constant"]
                } else {
                    &["zero", "constant=", "pd=", "computed-torque="]
                });
                let v = if law.ends_with('=') { mixed(rng, n, w) } else { String::new() };
                flag(&mut a, "--torque", format!("{law}{v}"));
            }
            if rng.chance(0.3) {
                flag(&mut a, "--kp", gains(rng, n));
            }
            if rng.chance(0.3) {
                flag(&mut a, "--kd", gains(rng, n));
            }
            if rng.chance(0.3) {
                let every: &[&str] = if wild { &["0", "1", "3", "1000", "-1", "x"] } else { &["1", "3", "1000"] };
                flag(&mut a, "--record-every", rng.pick(every).into());
            }
        }
        _ => unreachable!(),
    }
    // `info` has no --json: there it is a usage error now and then
    if rng.chance(if command == "info" { 0.1 } else { 0.8 }) {
        a.push("--json".into());
    }
    a
}

/// Runs `cases` random argument vectors of `command` (seeded by `seed`) and checks each.
fn check_command(command: &str, seed: u64, cases: usize) {
    let cases = std::env::var("SERIALINK_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(cases);
    let mut rng = Rng(seed);
    let mut codes = [0usize; 3];
    for case in 0..cases {
        let args = args_for(command, &mut rng);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, out, err) = run_within(Duration::from_secs(60), &refs);
        let context = format!("case {case} {}", shown(&refs));
        assert!((0..=2).contains(&code), "{context}: exit code {code}\n{err}");
        codes[code as usize] += 1;
        assert!(!err.contains("panicked") && !err.contains("internal error"), "{context}:\n{err}");
        if code == 2 {
            assert!(out.is_empty(), "{context}: stdout after a user error:\n{out}");
            assert!(err.contains("error"), "{context}: exit 2 without a message");
        } else if refs.contains(&"--json") {
            let v: Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{context}: not JSON ({e}):\n{out}"));
            assert_finite_json(&v, &context);
        } else {
            assert!(!out.contains("NaN") && !out.contains(" inf"), "{context}: a non-number printed:\n{out}");
        }
    }
    // shown with --nocapture: how the cases ended
    println!("{command}: {cases} cases, exit codes 0/1/2: {codes:?}");
}

#[test]
fn random_info_arguments() {
    check_command("info", 0x1, 100);
}

#[test]
fn random_fk_arguments() {
    check_command("fk", 0x2, 600);
}

#[test]
fn random_dynamics_arguments() {
    check_command("dynamics", 0x3, 600);
}

#[test]
fn random_ik_arguments() {
    check_command("ik", 0x4, 500);
}

#[test]
fn random_simulate_arguments() {
    check_command("simulate", 0x5, 500);
}

#[test]
fn random_demo_arguments() {
    // the demo's full run is tested elsewhere; here its folder checks and flags, which refuse
    // before anything runs
    let dir = fresh_dir("fuzz_demo");
    std::fs::write(dir.join("file.txt"), "x").unwrap();
    let mut rng = Rng(0x6);
    for case in 0..40 {
        let mut args: Vec<String> = vec!["demo".into()];
        match rng.below(4) {
            0 => args.extend(["--out".into(), s(&dir).into()]),
            1 => args.extend(["--out".into(), s(&dir.join("file.txt")).into()]),
            2 => args.extend(["--out".into(), String::new()]),
            _ => args.push(rng.pick(&["--outt", "--quick=1", "extra", "--out="]).into()),
        }
        if rng.chance(0.3) {
            args.push(rng.pick(&["--bogus", "--json", "x"]).into());
        }
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, out, err) = run_within(Duration::from_secs(60), &refs);
        assert_eq!(code, 2, "case {case} {refs:?}:\n{out}\n{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
