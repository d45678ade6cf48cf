//! Checks a model's own tests run on its optional fast paths. The layer trusts
//! [`CoSimModel::get_real_run`] and [`CoSimModel::set_real_run`] without looking at each value
//! (that is their point), so a model that implements them proves in its tests that they give
//! what its per-value methods give.

use crate::model::CoSimModel;
use crate::table::VarType;

/// What [`check_real_runs`] found: how many Real blocks the model read, and wrote, whole.
#[derive(Debug, PartialEq, Eq)]
pub struct Runs {
    pub read_whole: usize,
    pub written_whole: usize,
}

/// For every Real block of `M`'s build-time interface (an FMI 3.0 array): a whole read the model answers
/// must equal, bit for bit, the elements read one by one with `get_real`; a whole write the
/// model takes must be what `get_real` then reads back, and one it refuses must have written
/// nothing. Written blocks get their values back afterwards, so the model is left as it was.
/// The error names the first block that breaks the contract.
pub fn check_real_runs<M: CoSimModel>(model: &mut M) -> Result<Runs, String> {
    let mut runs = Runs {
        read_whole: 0,
        written_whole: 0,
    };
    let vars = crate::interface::<M>()
        .map_err(|e| format!("the model's interface: {e}"))?
        .variables();
    let firsts = vars
        .iter()
        .filter(|v| v.ty == VarType::Real && v.block.is_some_and(|b| b.index == 0));
    for first in firsts {
        let len = first.block.map_or(1, |b| b.len as usize);
        let vrs: Vec<u32> = (0..len as u32).map(|k| first.vr + k).collect();
        let fail = |what: &str| format!("the block from \"{}\": {what}", first.name);
        let by_value = |m: &M| -> Result<Vec<f64>, String> {
            vrs.iter()
                .map(|&vr| m.get_real(vr).map_err(|e| fail(&e.to_string())))
                .collect()
        };
        let Ok(before) = by_value(model) else {
            // Not readable now (an output before initialization): nothing to compare with.
            continue;
        };
        let mut whole = vec![0.0; len];
        if model
            .get_real_run(first.vr, &mut whole)
            .map_err(|e| fail(&e.to_string()))?
        {
            if !same_bits(&whole, &before) {
                return Err(fail(&format!(
                    "read whole {whole:?}, one by one {before:?}"
                )));
            }
            runs.read_whole += 1;
        }
        let other: Vec<f64> = before.iter().map(|x| x + 1.0).collect();
        let taken = model
            .set_real_run(first.vr, &other)
            .map_err(|e| fail(&e.to_string()))?;
        let after = by_value(model)?;
        if taken {
            if !same_bits(&after, &other) {
                return Err(fail(&format!("wrote {other:?} whole, read back {after:?}")));
            }
            for (&vr, &x) in vrs.iter().zip(&before) {
                model.set_real(vr, x).map_err(|e| fail(&e.to_string()))?;
            }
            runs.written_whole += 1;
        } else if !same_bits(&after, &before) {
            return Err(fail(&format!(
                "a refused whole write changed {before:?} to {after:?}"
            )));
        }
    }
    Ok(runs)
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}
