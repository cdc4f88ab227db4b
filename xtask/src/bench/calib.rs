//! The machine's effective clock and FMA rates, measured by `cpu_calib` (the C++ probe of the
//! Pinocchio anchor, `anchors/pinocchio/cpu_calib.cpp` of the shared folder) in the same run
//! as criterion, so that a table can be read against the speed the machine had at the time.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde::Deserialize;

use crate::XtaskError;

/// The environment variable that names the `cpu_calib.cpp` to build, overriding
/// [`default_calib_source`] (the `--cpu-calib FILE` flag overrides both).
pub const CALIB_ENV: &str = "SERIALINK_CPU_CALIB";

/// The compiler options of the build line in `cpu_calib.cpp`'s header.
pub const CALIB_CXXFLAGS: &[&str] = &["-O2", "-march=native", "-std=c++17"];

/// What one `cpu_calib` run printed; `None` for a quantity it did not print (the 512-bit
/// rate is only measured where the compiler targets AVX-512).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Calibration {
    /// Effective core clock (GHz): a chain of dependent one-cycle integer adds.
    pub clock_ghz: Option<f64>,
    /// Scalar FMAs retired per cycle (`vfmadd231sd`, ten independent accumulators).
    pub scalar_fma_per_cycle: Option<f64>,
    /// 256-bit FMAs (4 × f64) retired per cycle.
    pub ymm_fma_per_cycle: Option<f64>,
    /// 512-bit FMAs (8 × f64) retired per cycle.
    pub zmm_fma_per_cycle: Option<f64>,
}

#[derive(Deserialize)]
struct CalibLine {
    calib: Option<String>,
    value: Option<f64>,
}

impl Calibration {
    /// Takes the `{"calib": NAME, "value": X}` lines of `text` (`cpu_calib`'s output, or an
    /// anchor file that holds them beside its timings); lines without `calib`, names this
    /// struct does not keep, and blank lines are skipped.
    ///
    /// # Errors
    /// [`XtaskError::CalibOutput`] naming the first line that is not a JSON object, or a
    /// `calib` line without a numeric `value`; `command` names the source in the message.
    pub fn parse(text: &str, command: &str) -> Result<Self, XtaskError> {
        let mut c = Self::default();
        let bad = |i: usize, what: String| XtaskError::CalibOutput {
            command: command.to_string(),
            message: format!("on line {}: {what}", i + 1),
        };
        for (i, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let l: CalibLine = serde_json::from_str(line).map_err(|e| bad(i, format!("{e}: `{line}`")))?;
            let Some(name) = l.calib else { continue };
            let value = l.value.ok_or_else(|| bad(i, format!("no numeric value for `{name}`")))?;
            let slot = match name.as_str() {
                "effective_clock_GHz" => &mut c.clock_ghz,
                "scalar_fma_per_cycle" => &mut c.scalar_fma_per_cycle,
                "ymm_fma_per_cycle" => &mut c.ymm_fma_per_cycle,
                "zmm_fma_per_cycle" => &mut c.zmm_fma_per_cycle,
                _ => continue,
            };
            *slot = Some(value);
        }
        Ok(c)
    }

    /// [`Calibration::parse`] of a `cpu_calib` run's output, which must hold the effective clock
    /// (every rate is per cycle of it).
    ///
    /// # Errors
    /// As [`Calibration::parse`]; [`XtaskError::CalibOutput`] without an
    /// `effective_clock_GHz` line.
    pub fn from_output(text: &str, command: &str) -> Result<Self, XtaskError> {
        let c = Self::parse(text, command)?;
        if c.clock_ghz.is_none() {
            return Err(XtaskError::CalibOutput {
                command: command.to_string(),
                message: "no `effective_clock_GHz` line".to_string(),
            });
        }
        Ok(c)
    }
}

/// Where `cpu_calib.cpp` is looked for by default: `<root>/../shared/anchors/pinocchio/`, the
/// shared folder that sits beside the repository in CI.
#[must_use]
pub fn default_calib_source(root: &Path) -> PathBuf {
    root.join("../shared/anchors/pinocchio/cpu_calib.cpp")
}

/// The `cpu_calib.cpp` to build: `flag` (`--cpu-calib FILE`), else `env` (the value of
/// [`CALIB_ENV`]), else [`default_calib_source`]; relative paths are taken from `root`.
#[must_use]
pub fn calib_source(root: &Path, flag: Option<&Path>, env: Option<&Path>) -> PathBuf {
    flag.or(env).map_or_else(|| default_calib_source(root), |p| root.join(p))
}

/// The C++ compiler: `cxx` (the value of `$CXX`) if set and not empty, else `g++`.
#[must_use]
pub fn compiler(cxx: Option<&str>) -> String {
    cxx.filter(|c| !c.trim().is_empty()).unwrap_or("g++").to_string()
}

/// Compiles `source` with `cxx` and [`CALIB_CXXFLAGS`] into `out_dir/cpu_calib` (created if
/// needed) and returns the binary's path.
///
/// # Errors
/// [`XtaskError::CalibSourceMissing`] if `source` is not a file; [`XtaskError::Io`] if
/// `out_dir` cannot be created; [`XtaskError::Command`] if the compiler cannot be started or
/// fails (with the end of its error output).
pub fn compile(cxx: &str, source: &Path, out_dir: &Path) -> Result<PathBuf, XtaskError> {
    if !source.is_file() {
        return Err(XtaskError::CalibSourceMissing { path: source.to_path_buf(), env: CALIB_ENV });
    }
    std::fs::create_dir_all(out_dir).map_err(|e| XtaskError::io(out_dir, &e))?;
    let binary = out_dir.join("cpu_calib");
    let mut cmd = Command::new(cxx);
    cmd.args(CALIB_CXXFLAGS).arg(source).arg("-o").arg(&binary);
    let command = format!("{cxx} {} {} -o {}", CALIB_CXXFLAGS.join(" "), source.display(), binary.display());
    let out = cmd
        .output()
        .map_err(|e| XtaskError::Command { command: command.clone(), message: format!("could not start: {e}") })?;
    if !out.status.success() {
        return Err(XtaskError::Command {
            command,
            message: format!("failed ({}): {}", out.status, tail(&String::from_utf8_lossy(&out.stderr), 400)),
        });
    }
    Ok(binary)
}

/// Runs the `cpu_calib` binary once and parses what it prints (about a second).
///
/// # Errors
/// [`XtaskError::Command`] if it cannot be started or exits non-zero; as
/// [`Calibration::from_output`].
pub fn measure(binary: &Path) -> Result<Calibration, XtaskError> {
    let command = binary.display().to_string();
    let out = Command::new(binary)
        .output()
        .map_err(|e| XtaskError::Command { command: command.clone(), message: format!("could not start: {e}") })?;
    if !out.status.success() {
        return Err(XtaskError::Command { command, message: format!("failed ({})", out.status) });
    }
    Calibration::from_output(&String::from_utf8_lossy(&out.stdout), &command)
}

/// The last `max` bytes of `text` (whole characters), trimmed; what a failed compile said.
fn tail(text: &str, max: usize) -> &str {
    let text = text.trim();
    let mut start = text.len().saturating_sub(max);
    while !text.is_char_boundary(start) {
        start += 1;
    }
    &text[start..]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `cpu_calib`'s output on a machine with AVX-512 (format of its `printf`s).
    const OUTPUT: &str = r#"{"calib":"effective_clock_GHz","value":3.035}
{"calib":"imul_latency_cycles","value":2.93}
{"calib":"scalar_fma_latency_cycles","value":4.07}
{"calib":"scalar_fma_per_cycle","value":1.60}
{"calib":"ymm_fma_per_cycle","value":1.62}
{"calib":"zmm_fma_per_cycle","value":0.81}
{"calib":"sincos_ns_per_call","value":14.47}
{"calib":"sincos_cycles_per_call","value":43.9}
"#;

    #[test]
    fn parses_the_clock_and_the_three_fma_rates() {
        let c = Calibration::from_output(OUTPUT, "cpu_calib").unwrap();
        assert_eq!(
            c,
            Calibration {
                clock_ghz: Some(3.035),
                scalar_fma_per_cycle: Some(1.60),
                ymm_fma_per_cycle: Some(1.62),
                zmm_fma_per_cycle: Some(0.81),
            }
        );
    }

    #[test]
    fn a_cpu_without_avx512_has_no_512_bit_rate() {
        let text: String = OUTPUT.lines().filter(|l| !l.contains("zmm")).map(|l| format!("{l}\n")).collect();
        let c = Calibration::from_output(&text, "cpu_calib").unwrap();
        assert_eq!(c.zmm_fma_per_cycle, None);
        assert_eq!(c.ymm_fma_per_cycle, Some(1.62));
    }

    #[test]
    fn timing_lines_of_an_anchor_file_are_skipped() {
        let text = r#"{"calib":"effective_clock_GHz","value":3.5}

{"lib":"pinocchio-4.1.0","robot":"puma560","algo":"fk","ns_median":206.7,"build":"O3-march-native"}"#;
        let c = Calibration::parse(text, "anchor").unwrap();
        assert_eq!(c, Calibration { clock_ghz: Some(3.5), ..Calibration::default() });
        assert_eq!(Calibration::parse("", "anchor").unwrap(), Calibration::default());
    }

    #[test]
    fn bad_output_is_a_typed_error_naming_the_line() {
        let e = Calibration::from_output("{\"calib\":\"effective_clock_GHz\",\"value\":3.0}\nSegmentation fault", "cc")
            .unwrap_err();
        assert!(matches!(&e, XtaskError::CalibOutput { message, .. } if message.starts_with("on line 2")), "{e}");
        let e = Calibration::from_output(r#"{"calib":"ymm_fma_per_cycle","value":"fast"}"#, "cc").unwrap_err();
        assert!(matches!(e, XtaskError::CalibOutput { .. }));
        let e = Calibration::from_output(r#"{"calib":"ymm_fma_per_cycle"}"#, "cc").unwrap_err();
        assert!(e.to_string().contains("no numeric value for `ymm_fma_per_cycle`"), "{e}");
        let e = Calibration::from_output(r#"{"calib":"ymm_fma_per_cycle","value":1.0}"#, "cc").unwrap_err();
        assert!(e.to_string().contains("no `effective_clock_GHz` line"), "{e}");
    }

    #[test]
    fn the_source_is_the_flag_then_the_environment_then_the_shared_folder() {
        let root = Path::new("/repo");
        assert_eq!(calib_source(root, None, None), Path::new("/repo/../shared/anchors/pinocchio/cpu_calib.cpp"));
        assert_eq!(calib_source(root, None, Some(Path::new("/e/c.cpp"))), Path::new("/e/c.cpp"));
        assert_eq!(calib_source(root, Some(Path::new("f.cpp")), Some(Path::new("/e/c.cpp"))), Path::new("/repo/f.cpp"));
        assert_eq!(compiler(None), "g++");
        assert_eq!(compiler(Some(" ")), "g++");
        assert_eq!(compiler(Some("clang++")), "clang++");
    }

    #[test]
    fn a_missing_source_or_compiler_is_an_error_not_a_panic() {
        let dir = std::env::temp_dir().join(format!("xtask-calib-{}", std::process::id()));
        let e = compile("g++", &dir.join("nowhere.cpp"), &dir).unwrap_err();
        assert!(matches!(&e, XtaskError::CalibSourceMissing { env: CALIB_ENV, .. }), "{e}");
        assert!(e.to_string().contains(CALIB_ENV));
        std::fs::create_dir_all(&dir).unwrap();
        let source = dir.join("c.cpp");
        std::fs::write(&source, "int main() { return 0; }\n").unwrap();
        let e = compile("/nonexistent/c++-compiler", &source, &dir).unwrap_err();
        assert!(matches!(&e, XtaskError::Command { message, .. } if message.starts_with("could not start")), "{e}");
        let e = measure(&dir.join("no-binary")).unwrap_err();
        assert!(matches!(e, XtaskError::Command { .. }));
    }

    #[test]
    fn a_stand_in_probe_is_compiled_and_its_output_read() {
        // a program that prints cpu_calib's lines without timing anything: the figures are fixed
        let dir = std::env::temp_dir().join(format!("xtask-calib-build-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let source = dir.join("stand_in.cpp");
        std::fs::write(
            &source,
            "#include <cstdio>\nint main() {\n  std::printf(\"{\\\"calib\\\":\\\"effective_clock_GHz\\\",\\\"value\\\":2.500}\\n\");\n  \
             std::printf(\"{\\\"calib\\\":\\\"ymm_fma_per_cycle\\\",\\\"value\\\":1.25}\\n\");\n  return 0;\n}\n",
        )
        .unwrap();
        let cxx = compiler(std::env::var("CXX").ok().as_deref());
        match compile(&cxx, &source, &dir) {
            Ok(binary) => {
                assert_eq!(binary, dir.join("cpu_calib"));
                let c = measure(&binary).unwrap();
                assert_eq!((c.clock_ghz, c.ymm_fma_per_cycle, c.zmm_fma_per_cycle), (Some(2.5), Some(1.25), None));
            }
            // a machine without a C++ compiler: the error a run reports in its header
            Err(e) => assert!(
                matches!(&e, XtaskError::Command { message, .. } if message.starts_with("could not start")),
                "{e}"
            ),
        }
        let broken = dir.join("broken.cpp");
        std::fs::write(&broken, "int main( {\n").unwrap();
        let e = compile(&cxx, &broken, &dir).unwrap_err();
        assert!(matches!(e, XtaskError::Command { .. }), "{e}");
    }

    #[test]
    fn tail_keeps_whole_characters() {
        assert_eq!(tail("  abc  ", 10), "abc");
        assert_eq!(tail("xxµs", 2), "s");
        assert_eq!(tail("error: x", 1), "x");
    }
}
