//! The budget of docs/flight-controller.md, measured and enforced: instructions per controller
//! step (the TCG plugin's windows), the controller's stack high-water mark (its painted stack),
//! and the controller core's flash and static RAM (the C example's linker map).

use anyhow::{Result, bail};
use std::path::Path;

/// The targets for the proposed controller (issue 22): at most 10 % of a 1 kHz loop on a
/// 216 MHz M7 even at 2 cycles an instruction; stack and static RAM; flash.
pub const MAX_INSTRUCTIONS: u64 = 25_000;
pub const MAX_RAM: u64 = 32 * 1024;
pub const MAX_FLASH: u64 = 128 * 1024;

/// Instructions per step, over a run.
#[derive(Debug, Clone, Copy)]
pub struct Instructions {
    pub steps: usize,
    pub mean: f64,
    pub max: u64,
    /// The step with the most (0-based).
    pub max_at: usize,
    /// The most after the first step (which also initialises the observer and the filters).
    pub max_after_first: u64,
}

/// The plugin's windows of one run: the first is the empty calibration window (the markers'
/// own instructions), subtracted from each step's.
pub fn instructions(windows: &[u64]) -> Result<Instructions> {
    let Some((&calibration, steps)) = windows.split_first() else {
        bail!("the plugin counted no window");
    };
    if steps.is_empty() {
        bail!("the plugin counted no controller step");
    }
    let net: Vec<u64> = steps
        .iter()
        .map(|c| c.saturating_sub(calibration))
        .collect();
    let (max_at, &max) = net
        .iter()
        .enumerate()
        .max_by_key(|(_, c)| **c)
        .expect("not empty");
    Ok(Instructions {
        steps: net.len(),
        mean: net.iter().sum::<u64>() as f64 / net.len() as f64,
        max,
        max_at,
        max_after_first: net.iter().skip(1).copied().max().unwrap_or(0),
    })
}

/// Bytes the controller core puts in flash and in RAM, from a GNU ld map.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Footprint {
    /// Code and read-only data of the static library's objects (with `.data`'s initial values).
    pub flash: u64,
    /// The library's own `.data` and `.bss`.
    pub static_ram: u64,
    /// The gains blob (`octoftc_gains.o`'s read-only data).
    pub gains: u64,
}

/// Reads the input sections the map places (after "Linker script and memory map", so not the
/// discarded ones) and sums those of `library`'s members and of `gains_object`.
pub fn footprint(map: &str, library: &str, gains_object: &str) -> Footprint {
    let mut f = Footprint::default();
    let Some((_, placed)) = map.split_once("Linker script and memory map") else {
        return f;
    };
    // An input section is ` .name  0xADDRESS 0xSIZE file`, the name on a line of its own when
    // it is long.
    let mut pending: Option<String> = None;
    for line in placed.lines() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let (name, rest) = match (line.starts_with(' '), fields.first(), &pending) {
            (true, Some(first), _) if first.starts_with('.') && fields.len() == 1 => {
                pending = Some(first.to_string());
                continue;
            }
            (true, Some(first), _) if first.starts_with('.') || *first == "COMMON" => {
                (first.to_string(), &fields[1..])
            }
            (true, Some(first), Some(name)) if first.starts_with("0x") => {
                (name.clone(), &fields[..])
            }
            _ => {
                pending = None;
                continue;
            }
        };
        pending = None;
        let [address, size, file, ..] = rest else {
            continue;
        };
        if !address.starts_with("0x") {
            continue;
        }
        let Ok(size) = u64::from_str_radix(size.trim_start_matches("0x"), 16) else {
            continue;
        };
        let ram = name.starts_with(".bss") || name.starts_with(".data") || name == "COMMON";
        // What is loaded into flash: code, read-only data, `.data`'s initial values, the
        // unwinding tables (not `.comment`, `.ARM.attributes`, debug sections).
        let flash = [".text", ".rodata", ".data", ".ARM.exidx", ".ARM.extab"]
            .iter()
            .any(|prefix| name.starts_with(prefix));
        if file.contains(library) {
            f.flash += if flash { size } else { 0 };
            f.static_ram += if ram { size } else { 0 };
        } else if file.ends_with(gains_object) && flash {
            f.gains += size;
        }
    }
    f
}

/// One controller's row of the budget table.
pub struct Row {
    pub controller: String,
    pub instructions: Instructions,
    pub stack: u64,
}

/// The table (markdown, as docs/performance.md has it) of every controller's figures.
pub fn table(rows: &[Row], f: &Footprint, context: u64) -> String {
    let mut out = String::from(
        "| controller | mean instructions/step | max (at step) | max after the first step | stack high-water (B) | flash: core + gains (B) | RAM: context + static + stack (B) |\n|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        out.push_str(&format!(
            "| {} | {:.0} | {} ({}) | {} | {} | {} + {} | {} + {} + {} = {} |\n",
            r.controller,
            r.instructions.mean,
            r.instructions.max,
            r.instructions.max_at,
            r.instructions.max_after_first,
            r.stack,
            f.flash,
            f.gains,
            context,
            f.static_ram,
            r.stack,
            context + f.static_ram + r.stack,
        ));
    }
    out
}

/// The targets the proposed controller misses, each with its figure.
pub fn misses(proposed: &Row, f: &Footprint, context: u64) -> Vec<String> {
    let mut misses = Vec::new();
    if proposed.instructions.max > MAX_INSTRUCTIONS {
        misses.push(format!(
            "{} instructions in its longest step > {MAX_INSTRUCTIONS}",
            proposed.instructions.max
        ));
    }
    let ram = context + f.static_ram + proposed.stack;
    if ram > MAX_RAM {
        misses.push(format!("{ram} B of stack and static RAM > {MAX_RAM} B"));
    }
    if f.flash + f.gains > MAX_FLASH {
        misses.push(format!("{} B of flash > {MAX_FLASH} B", f.flash + f.gains));
    }
    misses
}

/// The map of `path`, for [`footprint`].
pub fn read_map(path: &Path) -> Result<String> {
    Ok(std::fs::read_to_string(path)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_is_read_by_input_section_and_member() {
        let map = "\
Discarded input sections

 .text.unused   0x00000000       0x40 /t/libftc_fc.a(ftc_fc.o)

Linker script and memory map

.text           0x00000000     0x2000
 *(.vectors)
 .vectors       0x00000000       0x40 /t/startup.o
 .text.octoftc_step
                0x00000040      0x1a4 /t/libftc_fc.a(ftc_fc-1.o)
                0x00000040                octoftc_step
 .rodata.gains  0x000001e4      0xd44 /t/c/octoftc_gains.o
 .rodata.x      0x00000f28       0x10 /t/libftc_fc.a(compiler_builtins-2.o)
 .ARM.attributes
                0x00000000       0x2e /t/libftc_fc.a(ftc_fc-1.o)
 .comment       0x00000000       0x1f /t/c/octoftc_gains.o
 *fill*         0x00000f38        0x8 
.data           0x20000000        0xc
 .data.y        0x20000000        0xc /t/libftc_fc.a(ftc_fc-1.o)
.bss            0x2000000c       0x20
 .bss.z         0x2000000c       0x20 /t/main.o
 COMMON         0x2000002c        0x4 /t/libftc_fc.a(ftc_fc-1.o)
";
        let f = footprint(map, "libftc_fc.a(", "octoftc_gains.o");
        assert_eq!(
            f,
            Footprint {
                flash: 0x1a4 + 0x10 + 0xc,
                static_ram: 0xc + 0x4,
                gains: 0xd44,
            }
        );
    }

    #[test]
    fn the_calibration_window_is_subtracted() {
        let i = instructions(&[12, 112, 312, 212]).unwrap();
        assert_eq!(
            (i.steps, i.max, i.max_at, i.max_after_first),
            (3, 300, 1, 300)
        );
        assert_eq!(i.mean, 200.0);
        assert!(instructions(&[12]).is_err());
    }

    #[test]
    fn a_miss_is_named_with_its_figure() {
        let row = |max, stack| Row {
            controller: "proposed".into(),
            instructions: Instructions {
                steps: 1,
                mean: 1.0,
                max,
                max_at: 0,
                max_after_first: max,
            },
            stack,
        };
        let f = Footprint {
            flash: 100_000,
            static_ram: 0,
            gains: 3396,
        };
        assert!(misses(&row(25_000, 20_000), &f, 4096).is_empty());
        let m = misses(&row(25_001, 30_000), &f, 4096);
        assert_eq!(m.len(), 2, "{m:?}");
        assert!(m[0].contains("25001") && m[1].contains("34096 B"));
    }
}
