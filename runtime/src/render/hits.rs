//! The geometry of shading points as structure of arrays: one column per
//! component of each [`Hit`] field, written by visibility. Binding a
//! kernel input reads only that input's columns (about 24 bytes a point
//! for a triple) instead of striding over whole 320-byte records, which
//! made binding memory-bound (docs/cpu.md, "Binding").

use crate::scene::Hit;
use std::ops::Range;

/// A triple's three columns.
pub type Triple = [Vec<f64>; 3];

/// The hits of a set of shading points, in the order they were pushed.
#[derive(Clone, Debug, Default)]
pub struct HitColumns {
    pub p: Triple,
    /// Shading normal.
    pub n: Triple,
    /// Geometric normal.
    pub ng: Triple,
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub s: Vec<f64>,
    pub t: Vec<f64>,
    pub dsdu: Vec<f64>,
    pub dsdv: Vec<f64>,
    pub dtdu: Vec<f64>,
    pub dtdv: Vec<f64>,
    pub dpdu: Triple,
    pub dpdv: Triple,
    pub dndu: Triple,
    pub dndv: Triple,
    /// The incident ray direction (unnormalized), eye to `p`.
    pub i: Triple,
    /// Vertex colours and opacities, where some hit has them; the hits
    /// without hold the object's own (`ShadingPoints::color`/`opacity`).
    pub cs: Option<Triple>,
    pub os: Option<Triple>,
}

fn push3(col: &mut Triple, v: [f64; 3]) {
    for (c, x) in col.iter_mut().zip(v) {
        c.push(x);
    }
}

fn reserve3(col: &mut Triple, n: usize) {
    for c in col {
        c.reserve_exact(n);
    }
}

fn at3(col: &Triple, i: usize) -> [f64; 3] {
    [col[0][i], col[1][i], col[2][i]]
}

impl HitColumns {
    /// Room for `n` hits, with vertex colour (opacity) columns when
    /// `colors` (`opacities`).
    pub fn with_capacity(n: usize, colors: bool, opacities: bool) -> HitColumns {
        let mut h = HitColumns {
            cs: colors.then(Triple::default),
            os: opacities.then(Triple::default),
            ..HitColumns::default()
        };
        for col in h.triples_mut() {
            reserve3(col, n);
        }
        for col in h.scalars_mut() {
            col.reserve_exact(n);
        }
        h
    }

    /// `hits` as columns, with the vertex colour (opacity) columns where
    /// some hit has them, `color` (`opacity`) for those without.
    pub fn from_hits(hits: &[Hit], color: [f64; 3], opacity: [f64; 3]) -> HitColumns {
        let mut cols = HitColumns::with_capacity(
            hits.len(),
            hits.iter().any(|h| h.cs.is_some()),
            hits.iter().any(|h| h.os.is_some()),
        );
        for h in hits {
            cols.push(h, color, opacity);
        }
        cols
    }

    fn triples_mut(&mut self) -> impl Iterator<Item = &mut Triple> {
        [
            &mut self.p,
            &mut self.n,
            &mut self.ng,
            &mut self.dpdu,
            &mut self.dpdv,
            &mut self.dndu,
            &mut self.dndv,
            &mut self.i,
        ]
        .into_iter()
        .chain(self.cs.as_mut())
        .chain(self.os.as_mut())
    }

    fn scalars_mut(&mut self) -> impl Iterator<Item = &mut Vec<f64>> {
        [
            &mut self.u,
            &mut self.v,
            &mut self.s,
            &mut self.t,
            &mut self.dsdu,
            &mut self.dsdv,
            &mut self.dtdu,
            &mut self.dtdv,
        ]
        .into_iter()
    }

    pub fn len(&self) -> usize {
        self.u.len()
    }

    pub fn is_empty(&self) -> bool {
        self.u.is_empty()
    }

    /// Appends `hit`; a vertex colour (opacity) it lacks is `color`
    /// (`opacity`) where the columns have them, and one it has is dropped
    /// where they do not.
    pub fn push(&mut self, hit: &Hit, color: [f64; 3], opacity: [f64; 3]) {
        push3(&mut self.p, hit.p);
        push3(&mut self.n, hit.n);
        push3(&mut self.ng, hit.ng);
        self.u.push(hit.u);
        self.v.push(hit.v);
        self.s.push(hit.s);
        self.t.push(hit.t);
        self.dsdu.push(hit.dsdu);
        self.dsdv.push(hit.dsdv);
        self.dtdu.push(hit.dtdu);
        self.dtdv.push(hit.dtdv);
        push3(&mut self.dpdu, hit.dpdu);
        push3(&mut self.dpdv, hit.dpdv);
        push3(&mut self.dndu, hit.dndu);
        push3(&mut self.dndv, hit.dndv);
        push3(&mut self.i, hit.i);
        if let Some(cs) = &mut self.cs {
            push3(cs, hit.cs.unwrap_or(color));
        }
        if let Some(os) = &mut self.os {
            push3(os, hit.os.unwrap_or(opacity));
        }
    }

    /// Hit `i` as a record (for the debugger and tests; binding reads
    /// the columns).
    pub fn get(&self, i: usize) -> Hit {
        Hit {
            p: at3(&self.p, i),
            n: at3(&self.n, i),
            ng: at3(&self.ng, i),
            u: self.u[i],
            v: self.v[i],
            s: self.s[i],
            t: self.t[i],
            dsdu: self.dsdu[i],
            dsdv: self.dsdv[i],
            dtdu: self.dtdu[i],
            dtdv: self.dtdv[i],
            dpdu: at3(&self.dpdu, i),
            dpdv: at3(&self.dpdv, i),
            dndu: at3(&self.dndu, i),
            dndv: at3(&self.dndv, i),
            i: at3(&self.i, i),
            cs: self.cs.as_ref().map(|c| at3(c, i)),
            os: self.os.as_ref().map(|c| at3(c, i)),
        }
    }
}

/// Points `range` of a triple's columns.
pub fn rows3(col: &Triple, range: Range<usize>) -> [&[f64]; 3] {
    [
        &col[0][range.clone()],
        &col[1][range.clone()],
        &col[2][range],
    ]
}

/// Points `range` of one column, as the three components of a triple
/// whose components are all that value.
pub fn rows1(col: &[f64], range: Range<usize>) -> [&[f64]; 3] {
    let c = &col[range];
    [c, c, c]
}
