//! Output files as users meet them: replacing an existing file (its mode, owner, symlinks,
//! hard links, read-only files), what killed runs leave behind, long names, and inputs that
//! cannot seek (a FIFO) or do not inflate.

use std::io::{Read, Write};
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::common::{files_in, run_binary, scratch};

const GOLDEN_CSV: &str = "curve,x,y\n0,0,1\n0,1,3\n0,2,1\n0,3,3\n";

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(&o));
    o
}

/// Tessellates `GOLDEN_CSV` into `output` on the CPU.
fn tessellate_into(output: &Path) -> Output {
    run_binary(&["tessellate", "-o", s(output), "--backend", "cpu", "-q"], GOLDEN_CSV.as_bytes())
}

/// What `tessellate_into` writes.
fn golden_output() -> String {
    String::from_utf8(ok(run_binary(&["tessellate", "--backend", "cpu", "-q"], GOLDEN_CSV.as_bytes())).stdout).unwrap()
}

#[test]
fn replacing_an_output_keeps_its_mode_owner_symlink_and_hard_links() {
    let dir = scratch("replace");
    let expected = golden_output();
    // Mode (and, as root, owner) carry over to the new file.
    let plain = dir.join("plain.csv");
    std::fs::write(&plain, "old\n").unwrap();
    std::fs::set_permissions(&plain, std::fs::Permissions::from_mode(0o640)).unwrap();
    let chowned = std::os::unix::fs::chown(&plain, Some(65534), Some(65534)).is_ok();
    ok(tessellate_into(&plain));
    let meta = std::fs::metadata(&plain).unwrap();
    assert_eq!(meta.mode() & 0o7777, 0o640, "mode kept");
    if chowned {
        assert_eq!((meta.uid(), meta.gid()), (65534, 65534), "owner kept");
    }
    assert_eq!(std::fs::read_to_string(&plain).unwrap(), expected);
    // A symlink stays a link; its target gets the output, with no temporary file beside either.
    std::fs::create_dir(dir.join("real")).unwrap();
    std::fs::write(dir.join("real/target.csv"), "old\n").unwrap();
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink("real/target.csv", &link).unwrap();
    ok(tessellate_into(&link));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "still a link");
    assert_eq!(std::fs::read_link(&link).unwrap(), Path::new("real/target.csv"));
    assert_eq!(std::fs::read_to_string(dir.join("real/target.csv")).unwrap(), expected);
    assert_eq!(files_in(&dir.join("real")), ["target.csv"]);
    // A hard-linked file is rewritten in place: every name sees the new output.
    let (first, second) = (dir.join("first.csv"), dir.join("second.csv"));
    std::fs::write(&first, "old\n").unwrap();
    std::fs::hard_link(&first, &second).unwrap();
    let inode = std::fs::metadata(&first).unwrap().ino();
    ok(tessellate_into(&first));
    assert_eq!(std::fs::read_to_string(&second).unwrap(), expected, "the other name sees the output");
    assert_eq!(std::fs::metadata(&first).unwrap().ino(), inode, "the same file");
    assert_eq!(files_in(&dir), ["first.csv", "link.csv", "plain.csv", "real", "second.csv"]);
}

/// A file with no write permission bit is refused, for root too (whom access() lets write
/// anything): exit 1, one sentence naming it, the file untouched and nothing left behind.
#[test]
fn a_read_only_output_is_refused() {
    let dir = scratch("read-only");
    let output = dir.join("out.csv");
    std::fs::write(&output, "keep me\n").unwrap();
    std::fs::set_permissions(&output, std::fs::Permissions::from_mode(0o444)).unwrap();
    let o = tessellate_into(&output);
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{message}");
    assert!(message.contains(s(&output)) && message.contains("read-only"), "{message}");
    assert_eq!(message.trim().lines().count(), 1, "one sentence: {message:?}");
    assert_eq!(std::fs::read_to_string(&output).unwrap(), "keep me\n");
    assert_eq!(std::fs::metadata(&output).unwrap().mode() & 0o777, 0o444);
    assert_eq!(files_in(&dir), ["out.csv"]);
}

/// Polls `done` every 10 ms for up to 20 s.
fn wait_until(what: &str, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < Duration::from_secs(20), "timed out waiting until {what}");
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Whether process `pid` has a file open in `folder`.
fn has_open_file_in(pid: u32, folder: &Path) -> bool {
    let Ok(fds) = std::fs::read_dir(format!("/proc/{pid}/fd")) else { return false };
    fds.flatten().any(|fd| std::fs::read_link(fd.path()).is_ok_and(|target| target.starts_with(folder)))
}

/// Starts the binary with `args` and `env`, its stdin left open after `input`.
fn start(args: &[&str], env: &[(&str, &Path)], input: &[u8]) -> std::process::Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cardinal-tess"))
        .args(args)
        .envs(env.iter().map(|&(k, v)| (k, v)))
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    child.stdin.as_mut().unwrap().write_all(input).unwrap();
    child
}

/// SIGKILL leaves no scratch file (they have no name), and the temporary output it leaves is
/// removed by the next run into that folder, with other runs' and look-alike files kept.
#[test]
fn killed_runs_leave_no_scratch_files_and_their_temporaries_go_at_the_next_run() {
    let dir = scratch("killed");
    let tmp = dir.join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    // Killed while copying NPZ from stdin into a scratch file.
    let mut child = start(&["tessellate", "--from", "npz", "--backend", "cpu", "-q"], &[("TMPDIR", &tmp)], b"PK");
    wait_until("the stdin copy is open", || has_open_file_in(child.id(), &tmp));
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(files_in(&tmp), Vec::<String>::new(), "no scratch file after SIGKILL");
    // Killed while writing a file: its temporary file stays, as nothing runs after SIGKILL.
    let out = dir.join("out.csv");
    let mut child = start(&["tessellate", "-o", s(&out), "--backend", "cpu", "-q"], &[], GOLDEN_CSV.as_bytes());
    wait_until("the temporary output exists", || files_in(&dir).iter().any(|n| n.ends_with(".tmp")));
    child.kill().unwrap();
    child.wait().unwrap();
    // A dead process's temporary (by name), and files that only look like one or are a live one's.
    let dead = Command::new("true").spawn().unwrap();
    let pid = dead.id();
    dead.wait_with_output().unwrap();
    std::fs::write(dir.join(format!(".cardinal-tess-{pid}-3.tmp")), "stale").unwrap();
    let kept = [
        format!(".cardinal-tess-{pid}-3.tmp.bak"),
        format!("x.cardinal-tess-{pid}-3.tmp"),
        format!(".cardinal-tess-{pid}-3-points.tmp"),
        format!(".cardinal-tess-{}-3.tmp", std::process::id()),
    ];
    for name in &kept {
        std::fs::write(dir.join(name), "keep").unwrap();
    }
    ok(tessellate_into(&out));
    let mut expected: Vec<String> = kept.to_vec();
    expected.extend(["out.csv".to_string(), "tmp".to_string()]);
    expected.sort();
    assert_eq!(files_in(&dir), expected);
}

/// A name of 250 bytes (the limit is 255) is written: temporary names do not grow with it.
#[test]
fn a_long_output_name_is_written() {
    let dir = scratch("long-name");
    let name = format!("{}.csv", "a".repeat(246));
    ok(tessellate_into(&dir.join(&name)));
    assert_eq!(files_in(&dir), [name]);
}

/// An NPZ input written by the tool (stored entries), and its path.
fn tool_npz(dir: &Path) -> (PathBuf, Vec<u8>) {
    let npz = dir.join("in.npz");
    ok(run_binary(&["tessellate", "-o", s(&npz), "--samples", "1", "--backend", "cpu", "-q"], GOLDEN_CSV.as_bytes()));
    let bytes = std::fs::read(&npz).unwrap();
    (npz, bytes)
}

#[test]
fn npz_from_a_fifo_reads_like_a_file() {
    let dir = scratch("fifo");
    let (npz, bytes) = tool_npz(&dir);
    let args = ["tessellate", "--from", "npz", "--backend", "cpu", "-q"];
    let expected = ok(run_binary(&[&args[..], &[s(&npz)]].concat(), b"")).stdout;
    let fifo = dir.join("pipe");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    // Not joined: should the binary never open the FIFO, the writer must not hang the test.
    let path = fifo.clone();
    std::thread::spawn(move || std::fs::OpenOptions::new().write(true).open(&path)?.write_all(&bytes));
    // Killed after 20 s: a reader that opens the FIFO twice waits for a second writer forever.
    let mut child = Command::new(env!("CARGO_BIN_EXE_cardinal-tess"))
        .args([&args[..], &[s(&fifo)]].concat())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() && started.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(10));
    }
    let _ = child.kill();
    // The output is small: it fits the pipe, so reading it after the exit cannot block the binary.
    assert_eq!(ok(child.wait_with_output().unwrap()).stdout, expected);
}

/// `archive` with its entries deflated (as numpy.savez_compressed writes).
fn deflated(archive: &[u8]) -> Vec<u8> {
    let mut input = zip::ZipArchive::new(std::io::Cursor::new(archive)).unwrap();
    let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for i in 0..input.len() {
        let mut entry = input.by_index(i).unwrap();
        let mut data = Vec::new();
        entry.read_to_end(&mut data).unwrap();
        out.start_file(entry.name(), options).unwrap();
        out.write_all(&data).unwrap();
    }
    out.finish().unwrap().into_inner()
}

/// Where the data of entry `name` starts, after its local header.
fn data_of(archive: &[u8], name: &str) -> usize {
    let at = (0..archive.len() - 30)
        .find(|&i| archive[i..].starts_with(b"PK\x03\x04") && archive[i + 30..].starts_with(name.as_bytes()))
        .expect("the entry's local header");
    let field = |k: usize| u16::from_le_bytes([archive[at + k], archive[at + k + 1]]) as usize;
    at + 30 + field(26) + field(28)
}

#[test]
fn a_corrupt_deflate_stream_names_the_entry() {
    let dir = scratch("bad-deflate");
    let (npz, bytes) = tool_npz(&dir);
    let mut archive = deflated(&bytes);
    let args = ["tessellate", "--from", "npz", "--backend", "cpu", "-q"];
    std::fs::write(&npz, &archive).unwrap();
    ok(run_binary(&[&args[..], &[s(&npz)]].concat(), b""));
    // 0xFF starts a block of the reserved type 3: the stream is corrupt from its first byte.
    let start = data_of(&archive, "points.npy");
    archive[start..start + 4].fill(0xFF);
    std::fs::write(&npz, &archive).unwrap();
    for (input, stdin) in [(s(&npz), &[][..]), ("-", &archive[..])] {
        let o = run_binary(&[&args[..], &[input]].concat(), stdin);
        let message = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{message}");
        for part in ["array `points`", "compressed data of entry `points.npy` is corrupt"] {
            assert!(message.contains(part), "message {message:?} lacks {part:?}");
        }
        assert_eq!(message.trim().lines().count(), 1, "one sentence: {message:?}");
    }
}

/// Runs the binary with `args`, stdin empty, stdout into `stdout`.
fn run_into(args: &[&str], stdout: Stdio) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cardinal-tess"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .output()
        .expect("binary starts")
}

/// `args` with `{out}` replaced by `out`.
fn with_output(args: &[&str], out: &str) -> Vec<String> {
    args.iter().map(|a| a.replace("{out}", out)).collect()
}

/// Every output flag of the CPU commands written to /dev/stdout as a pipe, as a file the
/// caller opened to append, and as a terminal, and to /dev/null: the bytes a regular output
/// file gets, nothing lost (`-o /dev/stdout | head` used to fail: the atomic replacement
/// followed the link to a pipe, which no rename replaces).
#[test]
fn every_output_flag_writes_into_pipes_appended_files_dev_null_and_terminals() {
    let dir = scratch("special-outputs");
    let input = dir.join("in.csv");
    std::fs::write(&input, GOLDEN_CSV).unwrap();
    let input = s(&input);
    // (command with `{out}` for the output path, whether its output is text a terminal keeps)
    let commands: [(Vec<&str>, bool); 4] = [
        (vec!["tessellate", input, "-o", "{out}", "--backend", "cpu", "-q"], true),
        (vec!["bezier", input, "-o", "{out}", "-q"], true),
        (vec!["mesh", input, "-o", "{out}", "--to", "obj", "--radius", "0.1", "-q"], true),
        (vec!["mesh", input, "-o", "{out}", "--to", "ply", "--radius", "0.1", "-q"], false),
    ];
    for (args, text) in &commands {
        let file = dir.join("regular");
        let args_file = with_output(args, s(&file));
        let args_file: Vec<&str> = args_file.iter().map(String::as_str).collect();
        ok(run_into(&args_file, Stdio::null()));
        let want = std::fs::read(&file).unwrap();
        assert!(!want.is_empty(), "{args:?}");
        for device in ["/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"] {
            let args_dev = with_output(args, device);
            let args_dev: Vec<&str> = args_dev.iter().map(String::as_str).collect();
            let piped = ok(run_into(&args_dev, Stdio::piped()));
            assert_eq!(piped.stdout, want, "{args_dev:?} into a pipe");
            // A file the caller opened to append keeps what it had.
            let log = dir.join("appended");
            std::fs::write(&log, "before\n").unwrap();
            let append = std::fs::OpenOptions::new().append(true).open(&log).unwrap();
            ok(run_into(&args_dev, Stdio::from(append)));
            assert_eq!(std::fs::read(&log).unwrap(), [b"before\n".as_slice(), &want].concat(), "{args_dev:?} >> file");
        }
        let args_null = with_output(args, "/dev/null");
        let args_null: Vec<&str> = args_null.iter().map(String::as_str).collect();
        assert!(ok(run_into(&args_null, Stdio::piped())).stdout.is_empty(), "{args_null:?}");
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device(), "/dev/null is still a device");
        if *text {
            // `script` (util-linux) gives the binary a terminal; it writes \n as \r\n.
            let line = with_output(args, "/dev/stdout").join(" ");
            let bin = env!("CARGO_BIN_EXE_cardinal-tess");
            let o = Command::new("script")
                .args(["-qec", &format!("{bin} {}", &line), "/dev/null"])
                .stdin(Stdio::null())
                .output()
                .expect("`script` from util-linux runs (Debian: bsdutils)");
            assert!(o.status.success(), "{line}: {}", String::from_utf8_lossy(&o.stdout));
            let shown = String::from_utf8_lossy(&o.stdout).replace("\r\n", "\n");
            assert_eq!(shown.as_bytes(), want, "{line} on a terminal");
        }
    }
    // A reader that stops early is not an error, as for `-`.
    let mut child = Command::new(env!("CARGO_BIN_EXE_cardinal-tess"))
        .args(["tessellate", input, "-o", "/dev/stdout", "--samples", "65536", "--backend", "cpu", "-q"])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap(); // then the pipe closes
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "a closed pipe: {}", stderr(&o));
}
