//! Output flags name their format by extension: one that names no format the command writes
//! is a usage error, so that `-o out.png` never quietly writes CSV into it.

use std::path::Path;

/// The output flags of a command: its name, and per flag the path given, the extensions the
/// command writes there and whether a `--to` named the format.
pub struct Outputs<'a> {
    pub command: &'static str,
    pub flags: Vec<(Option<&'a Path>, &'static [&'static str], bool)>,
}

impl Outputs<'_> {
    /// `Err(message)` for the first path whose extension names none of its formats (a path
    /// without an extension, `-` or /dev/stdout, takes the command's default format).
    pub fn check(&self) -> Result<(), String> {
        for &(path, extensions, to_given) in &self.flags {
            let Some(path) = path else { continue };
            let Some(extension) = path.extension() else { continue };
            let extension = extension.to_string_lossy().to_ascii_lowercase();
            if to_given || extensions.contains(&extension.as_str()) {
                continue;
            }
            let hint = if to_given_possible(self.command) { " (or name the format with --to)" } else { "" };
            return Err(format!(
                "{}: {} writes {}, not .{extension}{hint}",
                path.display(),
                self.command,
                either(extensions)
            ));
        }
        Ok(())
    }
}

/// Whether the command has a `--to` flag.
fn to_given_possible(command: &str) -> bool {
    matches!(command, "tessellate" | "bezier" | "mesh")
}

/// ".a", ".a or .b", ".a, .b or .c".
pub fn either(extensions: &[&str]) -> String {
    let dotted: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
    match dotted.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_extension_is_refused_unless_to_names_the_format() {
        fn tessellate(path: &str, to: bool) -> Outputs<'_> {
            Outputs {
                command: "tessellate",
                flags: vec![(Some(Path::new(path)), &["csv", "json", "npz", "svg"][..], to)],
            }
        }
        assert_eq!(
            tessellate("out.PNG", false).check().unwrap_err(),
            "out.PNG: tessellate writes .csv, .json, .npz or .svg, not .png (or name the format with --to)"
        );
        assert!(tessellate("out.png", true).check().is_ok());
        for fine in ["out.CSV", "out.npz", "-", "/dev/stdout", "out"] {
            assert!(tessellate(fine, false).check().is_ok(), "{fine}");
        }
        let render = Outputs { command: "render", flags: vec![(Some(Path::new("x.svg")), &["png"][..], false)] };
        assert_eq!(render.check().unwrap_err(), "x.svg: render writes .png, not .svg");
    }
}
