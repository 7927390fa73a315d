//! Statements: structured control flow onto Cranelift blocks, masked
//! (four lanes: both arms of an `if` run under their lanes, a loop runs
//! while any lane is in it) and branching (one lane) side by side, and
//! the loop budget each iteration counts against.

use super::*;

/// Loop iterations between two deadline checks.
pub(super) const DEADLINE_EVERY: i64 = 1 << 14;

/// The [`arm_weight`] from which a four-lane `if` arm is jumped over when
/// no lane takes it: a helper call, or about 32 vector instructions.
pub(super) const SKIPPED_ARM_WEIGHT: usize = 32;

/// About how many vector instructions (or lane-by-lane calls) a block
/// runs: what decides whether testing for a lane is worth it.
pub(super) fn arm_weight(k: &Kernel, block: &Block) -> usize {
    block
        .iter()
        .map(|s| match s {
            Stmt::Emit(a, b) => (*a..*b)
                .map(|i| expr_weight(&k.exprs()[Handle::new(i as usize)].expr))
                .sum(),
            Stmt::If { accept, reject, .. } => arm_weight(k, accept) + arm_weight(k, reject),
            Stmt::Loop {
                body, continuing, ..
            } => arm_weight(k, body) + arm_weight(k, continuing),
            Stmt::Store { .. } | Stmt::StoreElem { .. } | Stmt::Printf { .. } => 1,
            Stmt::Break | Stmt::Continue | Stmt::Fail { .. } => 0,
        })
        .sum()
}

/// A helper call weighs a whole arm; what runs lane by lane (a call per
/// lane, a load per lane) 4; the rest as the optimizer counts operations
/// ([`Expr::is_alu`]: constants and inputs are free).
pub(super) fn expr_weight(e: &Expr) -> usize {
    match e {
        Expr::Call(..) => SKIPPED_ARM_WEIGHT,
        Expr::Math(f, _) if externs::math_extern(*f).is_some() => 4,
        Expr::LoadElem(..)
        | Expr::Table(..)
        | Expr::NoiseTexel { .. }
        | Expr::NoiseSample { .. }
        | Expr::ImageSize { .. }
        | Expr::ImageTexel { .. }
        | Expr::SceneWords { .. } => 4,
        other => usize::from(other.is_alu()),
    }
}

impl<'a, 'f> Gen<'a, 'f> {
    pub(super) fn block(&mut self, block: &'a Block) -> Res<()> {
        for s in block {
            self.stmt(s)?;
        }
        Ok(())
    }

    /// One arm of a four-lane `if`, under `lanes`: an arm of at least
    /// [`SKIPPED_ARM_WEIGHT`] is jumped over when no lane takes it (as the
    /// interpreter skips an arm without lanes), a lighter one runs
    /// predicated, where the test would cost more than it saves.
    pub(super) fn arm(&mut self, block: &'a Block, lanes: Value) -> Res<()> {
        if arm_weight(self.k, block) < SKIPPED_ARM_WEIGHT {
            return self.block(block);
        }
        let (run, after) = (self.b.create_block(), self.b.create_block());
        let any = self.b.ins().vany_true(lanes);
        self.b.ins().brif(any, run, &[], after, &[]);
        self.b.switch_to_block(run);
        self.block(block)?;
        self.b.ins().jump(after, &[]);
        self.b.switch_to_block(after);
        Ok(())
    }

    pub(super) fn stmt(&mut self, s: &'a Stmt) -> Res<()> {
        match s {
            Stmt::Emit(a, b) => {
                for i in *a..*b {
                    let h = Handle::new(i as usize);
                    let v = self.expr(h)?;
                    self.vals[i as usize] = Some(v);
                }
            }
            Stmt::Store { local, value } => {
                let v = self.get(*value)?;
                let vars = self.scalars[local.index()].clone();
                if vars.len() != v.len() {
                    return err(format!("store of {value:?} into a local of another type"));
                }
                for (var, x) in vars.into_iter().zip(v) {
                    let x = if self.four() {
                        // Lanes not running keep their value (where the
                        // mask may have lost a lane since the pass began).
                        if self.all_lanes {
                            x
                        } else {
                            let m = self.lanes_now()?;
                            let old = self.b.use_var(var);
                            self.select(m, x, old)
                        }
                    } else {
                        x
                    };
                    self.b.def_var(var, x);
                }
            }
            Stmt::StoreElem {
                local,
                index,
                value,
            } if self.four() => {
                let v = self.get(*value)?;
                let ix = self.get1(*index)?;
                let m = self.lanes_now()?;
                for lane in 0..4u8 {
                    let i = self.b.ins().extractlane(ix, lane);
                    let on = self.b.ins().extractlane(m, lane);
                    let addr = self.element_lane(*local, i, lane)?;
                    let fl = MemFlagsData::trusted();
                    for (c, x) in v.iter().enumerate() {
                        let new = self.b.ins().extractlane(*x, lane);
                        let off = 16 * c as i32;
                        let ty = self.b.func.dfg.value_type(new);
                        let old = self.b.ins().load(ty, fl, addr, off);
                        let x = self.b.ins().select(on, new, old);
                        self.b.ins().store(fl, x, addr, off);
                    }
                }
            }
            Stmt::StoreElem {
                local,
                index,
                value,
            } => {
                let v = self.get(*value)?;
                let addr = self.element(*local, *index)?;
                let fl = MemFlagsData::trusted();
                for (c, x) in v.into_iter().enumerate() {
                    let x = self.b_store_word(x);
                    self.b.ins().store(fl, x, addr, 4 * c as i32);
                }
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } if self.four() => {
                // Predicated: each arm runs under its lanes' mask; after
                // it, the lanes of both arms that did not leave a loop.
                let c = self.get1(*cond)?;
                let outer = self.lanes_now()?;
                let not_c = self.not(c);
                let yes = self.b.ins().band(outer, c);
                let no = self.b.ins().band(outer, not_c);
                self.set_lanes(yes)?;
                self.arm(accept, yes)?;
                let after_yes = self.lanes_now()?;
                self.set_lanes(no)?;
                self.arm(reject, no)?;
                let after_no = self.lanes_now()?;
                let both = self.b.ins().bor(after_yes, after_no);
                self.set_lanes(both)?;
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                let c = self.get1(*cond)?;
                let (yes, no, merge) = (
                    self.b.create_block(),
                    self.b.create_block(),
                    self.b.create_block(),
                );
                self.b.ins().brif(c, yes, &[], no, &[]);
                self.b.switch_to_block(yes);
                self.block(accept)?;
                self.b.ins().jump(merge, &[]);
                self.b.switch_to_block(no);
                self.block(reject)?;
                self.b.ins().jump(merge, &[]);
                self.b.switch_to_block(merge);
            }
            Stmt::Loop {
                body,
                continuing,
                span,
            } if self.four() => {
                // While any lane runs: the body under the running lanes,
                // then `continuing` under them and the lanes that
                // continued; the lanes that broke run on after the loop.
                let site = self.unit.site(Site::Loop(*span));
                let broke = self.b.declare_var(types::I32X4);
                let continued = self.b.declare_var(types::I32X4);
                let none = self.iconst(0);
                self.b.def_var(broke, none);
                self.b.def_var(continued, none);
                let (head, run, exit) = (
                    self.b.create_block(),
                    self.b.create_block(),
                    self.b.create_block(),
                );
                self.b.ins().jump(head, &[]);
                self.b.switch_to_block(head);
                let running = self.lanes_now()?;
                let any = self.b.ins().vany_true(running);
                self.b.ins().brif(any, run, &[], exit, &[]);
                self.b.switch_to_block(run);
                self.count_iteration(site)?;
                self.loop_masks.push((broke, continued));
                self.block(body)?;
                let stayed = self.lanes_now()?;
                let back = self.b.use_var(continued);
                let again = self.b.ins().bor(stayed, back);
                self.set_lanes(again)?;
                let none = self.iconst(0);
                self.b.def_var(continued, none);
                self.block(continuing)?;
                self.loop_masks.pop();
                self.b.ins().jump(head, &[]);
                self.b.switch_to_block(exit);
                let out = self.b.use_var(broke);
                self.set_lanes(out)?;
            }
            Stmt::Loop {
                body,
                continuing,
                span,
            } => {
                let site = self.unit.site(Site::Loop(*span));
                let (head, cont, exit) = (
                    self.b.create_block(),
                    self.b.create_block(),
                    self.b.create_block(),
                );
                self.b.ins().jump(head, &[]);
                self.b.switch_to_block(head);
                self.count_iteration(site)?;
                self.loops.push((cont, exit));
                self.block(body)?;
                self.b.ins().jump(cont, &[]);
                self.b.switch_to_block(cont);
                self.block(continuing)?;
                self.b.ins().jump(head, &[]);
                self.loops.pop();
                self.b.switch_to_block(exit);
            }
            Stmt::Break | Stmt::Continue if self.four() => {
                let Some((broke, continued)) = self.loop_masks.last().copied() else {
                    return err("a break outside a loop");
                };
                let to = if matches!(s, Stmt::Break) {
                    broke
                } else {
                    continued
                };
                let now = self.lanes_now()?;
                let had = self.b.use_var(to);
                let joined = self.b.ins().bor(had, now);
                self.b.def_var(to, joined);
                let none = self.iconst(0);
                self.set_lanes(none)?;
            }
            Stmt::Break | Stmt::Continue => {
                let Some((cont, exit)) = self.loops.last().copied() else {
                    return err("a break outside a loop");
                };
                let to = if matches!(s, Stmt::Break) { exit } else { cont };
                self.b.ins().jump(to, &[]);
                self.after_terminator();
            }
            Stmt::Fail { message, at } => {
                let site = self.unit.site(Site::Fail {
                    span: self.k.exprs().span(*at),
                    message: message.clone(),
                });
                let st = self.b.ins().iconst(types::I32, i64::from(site));
                if self.four() {
                    // Only where a running lane reaches it.
                    let now = self.lanes_now()?;
                    let any = self.b.ins().vany_true(now);
                    let zero = self.b.ins().iconst(types::I32, 0);
                    let status = self.b.ins().select(any, st, zero);
                    self.propagate(status);
                } else {
                    self.b.ins().return_(&[st]);
                    self.after_terminator();
                }
            }
            // `printf` runs on the interpreter only; a kernel run with
            // printf on is given to the interpreter (see `kernel::run`).
            Stmt::Printf { .. } => {}
        }
        Ok(())
    }

    /// One more iteration of the point's budget; past it, the loop's
    /// status; every [`DEADLINE_EVERY`] iterations, the deadline.
    pub(super) fn count_iteration(&mut self, site: u32) -> Res<()> {
        let fl = MemFlagsData::trusted();
        let it = self
            .b
            .ins()
            .load(types::I64, fl, self.frame, frame::ITERATIONS);
        let it = self.b.ins().iadd_imm_s(it, 1);
        self.b.ins().store(fl, it, self.frame, frame::ITERATIONS);
        let budget = self.b.ins().load(types::I64, fl, self.frame, frame::BUDGET);
        let over = self.b.ins().icmp(IntCC::UnsignedGreaterThan, it, budget);
        let st = self.b.ins().iconst(types::I32, i64::from(site));
        let zero = self.b.ins().iconst(types::I32, 0);
        let status = self.b.ins().select(over, st, zero);
        self.propagate(status);
        let low = self.b.ins().band_imm_s(it, DEADLINE_EVERY - 1);
        let check = self.b.create_block();
        let go_on = self.b.create_block();
        self.b.ins().brif(low, go_on, &[], check, &[]);
        self.b.switch_to_block(check);
        let ptr = self.ptr();
        let env = self.env;
        let past = self
            .call_import("salt_cpu_past_deadline", &[ptr], Some(types::I32), &[env])?
            .expect("a result");
        let st = self.b.ins().iconst(types::I32, i64::from(STATUS_DEADLINE));
        let zero = self.b.ins().iconst(types::I32, 0);
        let status = self.b.ins().select(past, st, zero);
        self.propagate(status);
        self.b.ins().jump(go_on, &[]);
        self.b.switch_to_block(go_on);
        Ok(())
    }
}
