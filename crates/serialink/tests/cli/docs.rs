//! What the documentation promises (issue 11, item 7; issue 28, item 24): the Jacobian in the
//! end-effector frame from `fk`, help texts that say what they mean, the instructions of the
//! README and `docs/*.md`, and their examples against the real CLI: every command of every
//! `console` block in them run and its output compared with the lines shown, every flag of the
//! synopsis (`docs/cli.md`) in `--help`, and the robot file of `docs/robot-files.md` loaded,
//! with every key the error messages list documented beside it.

use super::*;

#[test]
fn fk_gives_the_jacobian_in_the_end_effector_frame() {
    let q = "0.1,0.7,-0.4,0.1,0.5,0.3";
    let world = json(&["fk", "puma560", "--q", q, "--json"]);
    let ee = json(&["fk", "puma560", "--q", q, "--frame", "ee", "--json"]);
    assert_eq!((world["J_frame"].as_str(), ee["J_frame"].as_str()), (Some("world"), Some("ee")));
    assert_eq!(world["T"], ee["T"]);
    // J_ee = [Rᵀ 0; 0 Rᵀ]·J_world, R the end-effector rotation
    let (t, jw, je) = (matrix(&world["T"]), matrix(&world["J"]), matrix(&ee["J"]));
    for col in 0..6 {
        for block in [0, 3] {
            for i in 0..3 {
                let rotated: f64 = (0..3).map(|k| t[k][i] * jw[block + k][col]).sum();
                assert!((rotated - je[block + i][col]).abs() < 1e-12, "row {} col {col}", block + i);
            }
        }
    }
    let text = ok(&["fk", "planar3", "--q", "0,pi/2,0", "--frame", "ee"]);
    assert!(text.contains("geometric, end-effector frame"), "{text}");
    user_error(&["fk", "planar3", "--q", "0,0,0", "--frame", "tool"], &["invalid value"]);
}

#[test]
fn fk_help_names_the_frames_without_placeholders() {
    let help = ok(&["fk", "--help"]);
    assert!(help.contains("--frames") && help.contains("from frame 0 (the base) to the last joint's frame"), "{help}");
    assert!(help.contains("--frame <FRAME>") && help.contains("end-effector frame"), "{help}");
    assert!(!help.contains("{0}") && !help.contains("{n}"), "{help}");
}

#[test]
fn the_docs_document_exit_codes_names_and_output_safety() {
    let readme = readme();
    // every page of docs/ is linked from the README's table of contents
    for (name, _) in doc_pages() {
        if name != "README.md" {
            assert!(readme.contains(&format!("]({name})")), "the README does not link {name}");
        }
    }
    for needle in
        ["cargo install --locked --path crates/serialink", "path separator", "fk --frame", "cargo test --workspace"]
    {
        assert!(readme.contains(needle), "README lacks `{needle}`");
    }
    let docs = doc_pages().into_iter().map(|(_, text)| text).collect::<Vec<_>>().join("\n");
    for needle in [
        "cargo install --locked --path crates/serialink",
        "**Exit codes**",
        "path separator",
        "**Output files**",
        "fk --frame",
        "fn main() -> Result<(), Box<dyn std::error::Error>>",
        "use fdyn_sim::{Robot,",
    ] {
        assert!(docs.contains(needle), "neither the README nor docs/*.md has `{needle}`");
    }
    assert!(!docs.contains("# Ok::<"), "the docs show complete programs, no rustdoc-hidden lines");
}

/// The README at the workspace root.
fn readme() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md")).unwrap()
}

/// The README and every page of `docs/`, each with its path relative to the workspace root,
/// the README first, then the pages by name.
fn doc_pages() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut pages: Vec<String> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|name| name.ends_with(".md"))
        .map(|name| format!("docs/{name}"))
        .collect();
    pages.sort();
    assert!(pages.len() >= 5, "docs/ holds {pages:?}");
    pages.insert(0, "README.md".to_string());
    pages.into_iter().map(|p| (p.clone(), std::fs::read_to_string(root.join(&p)).unwrap())).collect()
}

/// The page of `docs/` called `name`.
fn doc_page(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs").join(name)).unwrap()
}

/// One command of a `console` block of a page and the lines shown below it.
#[derive(Debug)]
struct Example {
    command: String,
    shown: Vec<String>,
}

/// The commands (`$ …` lines) of a page's `console` blocks, each with the lines shown
/// below it up to the next command or the end of the block.
fn console_examples(page: &str) -> Vec<Example> {
    let mut examples: Vec<Example> = Vec::new();
    let mut block: Option<usize> = None; // index of the block's first example
    for line in page.lines() {
        match (&block, line) {
            (None, "```console") => block = Some(examples.len()),
            (None, _) => {}
            (Some(_), "```") => block = None,
            (Some(first), _) => match line.strip_prefix("$ ") {
                Some(command) => examples.push(Example { command: command.to_string(), shown: Vec::new() }),
                None => {
                    assert!(examples.len() > *first, "a console block shows `{line}` before any command");
                    examples.last_mut().unwrap().shown.push(line.to_string());
                }
            },
        }
    }
    examples
}

/// The lines of a page's fenced block whose first line starts with `first`.
fn fenced_block(page: &str, fence: &str, first: &str) -> Vec<String> {
    let mut lines = page.lines();
    while let Some(line) = lines.next() {
        if line == fence {
            let block: Vec<String> = lines.by_ref().take_while(|l| *l != "```").map(str::to_string).collect();
            if block.first().is_some_and(|l| l.starts_with(first)) {
                return block;
            }
        }
    }
    panic!("the page has no {fence} block starting with `{first}`")
}

/// `line` with the durations that differ from run to run replaced by `#`: the wall-clock time
/// `simulate` prints, and the times on the demo's progress lines.
fn mask_times(line: &str) -> String {
    let suffix = if line.starts_with("demo: ") { " s" } else { " s wall clock" };
    let mut out = String::new();
    let mut rest = line;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let len = rest[start..].find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(rest.len() - start);
        let (number, after) = rest[start..].split_at(len);
        let ends = after.strip_prefix(suffix).is_some_and(|a| !a.starts_with(|c: char| c.is_alphanumeric()));
        out.push_str(if ends { "#" } else { number });
        rest = after;
    }
    out.push_str(rest);
    out
}

/// Whether an output line is the line a page shows: word for word once the times are
/// masked, where a number below 1e-9 in magnitude (rounding noise, such as an energy balance
/// of −1.9e-12 J, which differs between builds) matches any other such number.
fn same_line(shown: &str, actual: &str) -> bool {
    let noise = |w: &str| w.trim_end_matches([',', ')', ';']).parse::<f64>().is_ok_and(|v| v.abs() < 1e-9);
    let (shown, actual) = (mask_times(shown), mask_times(actual));
    let (a, b): (Vec<&str>, Vec<&str>) = (shown.split_whitespace().collect(), actual.split_whitespace().collect());
    a.len() == b.len() && a.iter().zip(&b).all(|(x, y)| x == y || (noise(x) && noise(y)))
}

/// Whether the output lines `actual` are what a page `shown`: line for line
/// ([`same_line`]), a shown line that starts with `…` standing for any number of lines.
fn shows(shown: &[String], actual: &[&str]) -> bool {
    match shown.split_first() {
        None => actual.is_empty(),
        Some((first, rest)) if first.starts_with('…') => (0..=actual.len()).any(|k| shows(rest, &actual[k..])),
        Some((first, rest)) => actual.first().is_some_and(|a| same_line(first, a)) && shows(rest, &actual[1..]),
    }
}

/// Runs `command` as the shell of the pages' examples does, in `dir`, with the binary under
/// test first on the PATH as `serialink` (and `cargo run --release -p serialink --` standing for
/// it): the exit code and what a terminal shows, stdout and stderr in the order written.
fn run_shell(dir: &Path, command: &str) -> (i32, String) {
    let command = command.replacen("cargo run --release -p serialink -- ", "serialink ", 1);
    let bin_dir = Path::new(BIN).parent().unwrap().to_path_buf();
    let path = std::env::var_os("PATH").unwrap_or_default();
    let path = std::env::join_paths(std::iter::once(bin_dir).chain(std::env::split_paths(&path))).unwrap();
    // the newline ends a trailing `# comment` before the brace
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("{{ {command}\n}} 2>&1"))
        .current_dir(dir)
        .env("PATH", path)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let code = out.status.code().unwrap_or_else(|| panic!("`{command}` was killed: {:?}", out.status));
    (code, String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The robot file of the error example (`docs/cli.md`): line 3 has the typo `masss`.
const ARM_WITH_A_TYPO: &str = "name = \"arm\"\n[[joints]]\nmasss = 2.0\n";

#[test]
fn the_docs_console_examples_show_the_real_output() {
    let pages = doc_pages();
    let examples: Vec<(&str, Example)> = pages
        .iter()
        .flat_map(|(name, text)| console_examples(text).into_iter().map(move |e| (name.as_str(), e)))
        .collect();
    // the demo and fk (README); fk, two of dynamics, two of ik, simulate, and the three
    // mistakes (docs/cli.md)
    assert!(examples.len() >= 11, "{} console examples found: {examples:#?}", examples.len());
    for page in ["README.md", "docs/cli.md"] {
        assert!(examples.iter().any(|(name, _)| *name == page), "{page} shows no console example");
    }
    let dir = fresh_dir("readme_examples");
    std::fs::write(dir.join("arm.toml"), ARM_WITH_A_TYPO).unwrap();
    let mut failures = Vec::new();
    for (page, e) in &examples {
        if e.command.contains("arm.toml") {
            assert!(e.command.contains("line 3 of arm.toml says `masss = 2.0`"), "{}", e.command);
        }
        let (code, output) = run_shell(&dir, &e.command);
        let actual: Vec<&str> = output.lines().collect();
        // a command that fails ends with its error message
        let fails = e.shown.last().is_some_and(|l| l.starts_with("error: "));
        if !shows(&e.shown, &actual) || (code != 0) != fails {
            failures.push(format!(
                "$ {}\n--- {page} shows:\n{}\n--- the command printed (exit code {code}):\n{output}",
                e.command,
                e.shown.join("\n")
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "examples of the docs that drifted from the real output:\n\n{}",
        failures.join("\n\n")
    );
}

#[test]
fn the_docs_robot_file_loads_and_its_section_names_every_key() {
    let page = doc_page("robot-files.md");
    let dir = fresh_dir("readme_robot_file");
    let toml = fenced_block(&page, "```toml", "name = \"two-link\"").join("\n");
    std::fs::write(dir.join("two-link.toml"), &toml).unwrap();
    let info = ok(&["info", s(&dir.join("two-link.toml"))]);
    assert!(info.contains("two-link") && info.contains("0.25") && info.contains("100"), "{info}");
    // the keys a robot file may have, as the real error messages list them: a joint's and
    // the robot's, each documented in the section that shows the file
    let start = page.find("A robot file, in TOML").unwrap();
    let section = &page[start..start + page[start..].find("\n## ").unwrap_or(page.len() - start)];
    std::fs::write(dir.join("arm.toml"), ARM_WITH_A_TYPO).unwrap();
    std::fs::write(dir.join("top.toml"), "nme = \"arm\"\n[[joints]]\n").unwrap();
    for (file, field) in [("arm.toml", "joints[0].masss"), ("top.toml", "nme")] {
        let err = user_error(&["info", s(&dir.join(file))], &[field, "expected one of"]);
        let keys = err.split("expected one of").nth(1).unwrap();
        let keys: Vec<&str> = keys.split(',').map(|k| k.trim().trim_matches('`')).collect();
        assert!(keys.len() > 5, "{err}");
        for key in keys {
            assert!(section.contains(&format!("`{key}`")), "docs/robot-files.md lacks `{key}`");
        }
    }
}

#[test]
fn the_cli_reference_synopsis_names_only_real_flags() {
    let page = doc_page("cli.md");
    let synopsis = fenced_block(&page, "```text", "serialink info ROBOT");
    let mut commands: Vec<(String, Vec<String>)> = Vec::new();
    for line in &synopsis {
        let words = line.split_whitespace().map(|w| w.trim_matches(|c| "[]()|".contains(c)));
        if let Some(rest) = line.strip_prefix("serialink ") {
            commands.push((rest.split_whitespace().next().unwrap().to_string(), Vec::new()));
        }
        let flags = words.flat_map(|w| w.split(['[', ']', '(', ')', '|'])).filter(|w| w.starts_with("--"));
        commands.last_mut().unwrap().1.extend(flags.map(|f| f.split('=').next().unwrap().to_string()));
    }
    assert!(commands.len() >= 9, "{commands:?}");
    for (command, flags) in &commands {
        let help = ok(&[command, "--help"]);
        for flag in flags {
            assert!(
                help.contains(&format!("{flag} ")) || help.contains(&format!("{flag}\n")),
                "{command} --help lacks {flag}"
            );
        }
    }
}
