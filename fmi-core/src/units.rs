//! Unit strings → SI base-unit exponents, for `<UnitDefinitions>`.
//!
//! Syntax (Modelica/FMI unit strings, without SI prefixes): `numerator ["/" denominator]`,
//! each a `.`-separated product of `symbol[exponent]`, e.g. `m/s2`, `kg.m2`, `N.m.s2`, `1/s`,
//! `rad/s`. Symbols are whole letter runs (so `ms` is an error, not m·s). Prefixes (`mm`, `km`)
//! are deliberately unsupported: the project states quantities in SI units.

/// The FMI 2.0 `<BaseUnit>` of a unit: exponents of kg, m, s, A, K, mol, cd, rad and a factor.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
    pub factor: f64,
}

impl BaseUnit {
    const ONE: BaseUnit = BaseUnit {
        kg: 0,
        m: 0,
        s: 0,
        a: 0,
        k: 0,
        mol: 0,
        cd: 0,
        rad: 0,
        factor: 1.0,
    };

    /// The exponents in `<BaseUnit>` attribute order, with their attribute names.
    pub fn exponents(&self) -> [(&'static str, i32); 8] {
        [
            ("kg", self.kg),
            ("m", self.m),
            ("s", self.s),
            ("A", self.a),
            ("K", self.k),
            ("mol", self.mol),
            ("cd", self.cd),
            ("rad", self.rad),
        ]
    }

    fn pow_mul(mut self, o: &BaseUnit, e: i32) -> BaseUnit {
        self.kg += o.kg * e;
        self.m += o.m * e;
        self.s += o.s * e;
        self.a += o.a * e;
        self.k += o.k * e;
        self.mol += o.mol * e;
        self.cd += o.cd * e;
        self.rad += o.rad * e;
        self.factor *= o.factor.powi(e);
        self
    }
}

/// Exponents in the order kg, m, s, A, K, mol, cd, rad.
const fn bu(e: [i32; 8]) -> BaseUnit {
    BaseUnit {
        kg: e[0],
        m: e[1],
        s: e[2],
        a: e[3],
        k: e[4],
        mol: e[5],
        cd: e[6],
        rad: e[7],
        factor: 1.0,
    }
}

fn symbol(sym: &str) -> Option<BaseUnit> {
    Some(match sym {
        "kg" => bu([1, 0, 0, 0, 0, 0, 0, 0]),
        "g" => BaseUnit {
            factor: 1e-3,
            ..bu([1, 0, 0, 0, 0, 0, 0, 0])
        },
        "m" => bu([0, 1, 0, 0, 0, 0, 0, 0]),
        "s" => bu([0, 0, 1, 0, 0, 0, 0, 0]),
        "A" => bu([0, 0, 0, 1, 0, 0, 0, 0]),
        "K" => bu([0, 0, 0, 0, 1, 0, 0, 0]),
        "mol" => bu([0, 0, 0, 0, 0, 1, 0, 0]),
        "cd" => bu([0, 0, 0, 0, 0, 0, 1, 0]),
        "rad" => bu([0, 0, 0, 0, 0, 0, 0, 1]),
        "deg" => BaseUnit {
            factor: core::f64::consts::PI / 180.0,
            ..bu([0, 0, 0, 0, 0, 0, 0, 1])
        },
        "N" => bu([1, 1, -2, 0, 0, 0, 0, 0]),
        "Hz" => bu([0, 0, -1, 0, 0, 0, 0, 0]),
        "J" => bu([1, 2, -2, 0, 0, 0, 0, 0]),
        "W" => bu([1, 2, -3, 0, 0, 0, 0, 0]),
        "Pa" => bu([1, -1, -2, 0, 0, 0, 0, 0]),
        "V" => bu([1, 2, -3, -1, 0, 0, 0, 0]),
        _ => return None,
    })
}

fn product(s: &str, allow_one: bool) -> Result<BaseUnit, String> {
    if allow_one && s == "1" {
        return Ok(BaseUnit::ONE);
    }
    let mut acc = BaseUnit::ONE;
    for f in s.split('.') {
        let split = f
            .find(|c: char| !c.is_ascii_alphabetic())
            .unwrap_or(f.len());
        let (sym, exp) = f.split_at(split);
        if sym.is_empty() {
            return Err(format!("factor \"{f}\" has no unit symbol"));
        }
        let base = symbol(sym).ok_or_else(|| format!("unknown unit symbol \"{sym}\""))?;
        let e: i32 = if exp.is_empty() {
            1
        } else {
            let ok = exp.strip_prefix(['+', '-']).unwrap_or(exp);
            if ok.is_empty() || !ok.bytes().all(|b| b.is_ascii_digit()) {
                return Err(format!("bad exponent \"{exp}\" in \"{f}\""));
            }
            exp.parse().map_err(|_| format!("bad exponent \"{exp}\""))?
        };
        if e == 0 {
            return Err(format!("zero exponent in \"{f}\""));
        }
        acc = acc.pow_mul(&base, e);
    }
    Ok(acc)
}

/// Parse a unit string into its base-unit representation.
pub fn parse(unit: &str) -> Result<BaseUnit, String> {
    if unit.is_empty() {
        return Err("empty unit string".into());
    }
    let mut parts = unit.split('/');
    let num = parts.next().unwrap_or_default();
    let den = parts.next();
    if parts.next().is_some() {
        return Err("more than one '/'".into());
    }
    let n = product(num, true)?;
    match den {
        None => {
            if num == "1" {
                return Err("\"1\" alone: omit the unit for dimensionless quantities".into());
            }
            Ok(n)
        }
        Some(d) => Ok(n.pow_mul(&product(d, false)?, -1)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn common_units() {
        let t = |u: &str| parse(u).unwrap();
        assert_eq!(t("m/s2").exponents()[1..3], [("m", 1), ("s", -2)]);
        assert_eq!(t("N.s2").kg, 1);
        assert_eq!(t("N.s2").m, 1);
        assert_eq!(t("N.s2").s, 0);
        assert_eq!(t("N.m.s2").m, 2);
        assert_eq!(t("kg.m2").m, 2);
        assert_eq!(t("1/s").s, -1);
        assert_eq!(t("Hz"), t("1/s"));
        assert_eq!(t("rad/s").rad, 1);
        assert_eq!(t("N/m"), t("kg/s2"));
        assert!((t("deg").factor - 0.017453292519943295).abs() < 1e-18);
    }

    #[test]
    fn bad_units() {
        for u in ["", "ms", "m/s/s", "m^2", "1", "m0", "m.", "/s", "km"] {
            assert!(parse(u).is_err(), "{u}");
        }
    }
}
