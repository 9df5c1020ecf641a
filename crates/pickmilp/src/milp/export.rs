//! Writers for the CPLEX LP and free MPS formats, read by HiGHS, Gurobi, CPLEX, SCIP and CBC.
//!
//! The objective's constant (1 from J_time) is carried by a column fixed at 1, because the
//! formats disagree on how a constant is written (LP readers differ on a bare number, and
//! the sign of an objective RHS in MPS differs between solvers). Every exported model has
//! the same optimum as our own solve, constant included.

use std::fmt::Write;

use crate::milp::{ColumnKind, Milp, Sense};

/// Name of the fixed column carrying the objective constant.
pub const CONSTANT_COLUMN: &str = "obj_constant";

/// Terms per line in LP files (CPLEX reads lines up to 510 characters).
const TERMS_PER_LINE: usize = 6;

fn num(x: f64) -> String {
    // Shortest text that reads back to the same f64.
    format!("{x:?}")
}

fn signed_term(out: &mut String, coef: f64, name: &str) {
    let sign = if coef < 0.0 { '-' } else { '+' };
    let _ = write!(out, " {sign} {} {name}", num(coef.abs()));
}

/// The model in CPLEX LP format.
pub fn to_lp(milp: &Milp, title: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "\\ {}", title.replace('\n', " "));
    let _ = writeln!(
        out,
        "\\ written by pickmilp; the objective constant is the fixed column {CONSTANT_COLUMN}"
    );
    out.push_str("Minimize\n obj:");
    let mut written = 0;
    for (c, &coef) in milp.objective.iter().enumerate() {
        if coef != 0.0 {
            signed_term(&mut out, coef, &milp.columns[c].name);
            written += 1;
            if written % TERMS_PER_LINE == 0 {
                out.push_str("\n ");
            }
        }
    }
    signed_term(&mut out, milp.objective_constant, CONSTANT_COLUMN);
    out.push_str("\nSubject To\n");
    for row in &milp.rows {
        let _ = write!(out, " {}:", row.name);
        if row.terms.is_empty() {
            // An empty row still says something (0 ≤ rhs); keep it so the file is complete.
            let _ = write!(out, " 0 {CONSTANT_COLUMN}");
        }
        for (n, &(c, coef)) in row.terms.iter().enumerate() {
            signed_term(&mut out, coef, &milp.columns[c].name);
            if (n + 1) % TERMS_PER_LINE == 0 && n + 1 < row.terms.len() {
                out.push_str("\n  ");
            }
        }
        let op = match row.sense {
            Sense::Le => "<=",
            Sense::Ge => ">=",
            Sense::Eq => "=",
        };
        let _ = writeln!(out, " {op} {}", num(row.rhs));
    }
    out.push_str("Bounds\n");
    for col in &milp.columns {
        let lo = if col.lower.is_finite() {
            num(col.lower)
        } else {
            "-inf".into()
        };
        let hi = if col.upper.is_finite() {
            num(col.upper)
        } else {
            "+inf".into()
        };
        if col.lower == col.upper {
            let _ = writeln!(out, " {} = {lo}", col.name);
        } else {
            let _ = writeln!(out, " {lo} <= {} <= {hi}", col.name);
        }
    }
    let _ = writeln!(out, " {CONSTANT_COLUMN} = 1");
    out.push_str("Binaries\n");
    for col in milp.columns.iter().filter(|c| c.kind == ColumnKind::Binary) {
        let _ = writeln!(out, " {}", col.name);
    }
    out.push_str("End\n");
    out
}

/// The model in free MPS format.
pub fn to_mps(milp: &Milp, title: &str) -> String {
    let mut out = String::new();
    let name: String = title
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    let name = if name.is_empty() {
        "pickmilp".into()
    } else {
        name
    };
    let _ = writeln!(out, "NAME {name}");
    mps_rows(milp, &mut out);
    mps_columns(milp, &mut out);
    out.push_str("RHS\n");
    for row in milp.rows.iter().filter(|r| r.rhs != 0.0) {
        let _ = writeln!(out, "    rhs {} {}", row.name, num(row.rhs));
    }
    mps_bounds(milp, &mut out);
    out.push_str("ENDATA\n");
    out
}

/// The ROWS section: the objective, then every row's sense.
fn mps_rows(milp: &Milp, out: &mut String) {
    out.push_str("ROWS\n N obj\n");
    for row in &milp.rows {
        let kind = match row.sense {
            Sense::Le => 'L',
            Sense::Ge => 'G',
            Sense::Eq => 'E',
        };
        let _ = writeln!(out, " {kind} {}", row.name);
    }
}

/// The COLUMNS section, column by column, binaries between integer markers, and the
/// objective's constant as a column fixed to 1.
fn mps_columns(milp: &Milp, out: &mut String) {
    let mut entries: Vec<Vec<(usize, f64)>> = vec![Vec::new(); milp.columns.len()];
    for (r, row) in milp.rows.iter().enumerate() {
        for &(c, coef) in &row.terms {
            entries[c].push((r, coef));
        }
    }
    out.push_str("COLUMNS\n");
    let mut in_integer_block = false;
    for (c, col) in milp.columns.iter().enumerate() {
        let binary = col.kind == ColumnKind::Binary;
        if binary != in_integer_block {
            let marker = if binary { "INTORG" } else { "INTEND" };
            let _ = writeln!(out, "    MARKER 'MARKER' '{marker}'");
            in_integer_block = binary;
        }
        let mut any = false;
        if milp.objective[c] != 0.0 {
            let _ = writeln!(out, "    {} obj {}", col.name, num(milp.objective[c]));
            any = true;
        }
        for &(r, coef) in &entries[c] {
            let _ = writeln!(out, "    {} {} {}", col.name, milp.rows[r].name, num(coef));
            any = true;
        }
        if !any {
            // A column in no row and not in the objective must still be declared.
            let _ = writeln!(out, "    {} obj 0", col.name);
        }
    }
    if in_integer_block {
        out.push_str("    MARKER 'MARKER' 'INTEND'\n");
    }
    let _ = writeln!(
        out,
        "    {CONSTANT_COLUMN} obj {}",
        num(milp.objective_constant)
    );
}

/// The BOUNDS section.
fn mps_bounds(milp: &Milp, out: &mut String) {
    out.push_str("BOUNDS\n");
    for col in &milp.columns {
        if col.lower == col.upper {
            let _ = writeln!(out, " FX bnd {} {}", col.name, num(col.lower));
            continue;
        }
        match (col.lower.is_finite(), col.upper.is_finite()) {
            (false, false) => {
                let _ = writeln!(out, " FR bnd {}", col.name);
            }
            (false, true) => {
                let _ = writeln!(out, " MI bnd {}", col.name);
                let _ = writeln!(out, " UP bnd {} {}", col.name, num(col.upper));
            }
            (true, up) => {
                let _ = writeln!(out, " LO bnd {} {}", col.name, num(col.lower));
                if up {
                    let _ = writeln!(out, " UP bnd {} {}", col.name, num(col.upper));
                } else {
                    let _ = writeln!(out, " PL bnd {}", col.name);
                }
            }
        }
    }
    let _ = writeln!(out, " FX bnd {CONSTANT_COLUMN} 1");
}
