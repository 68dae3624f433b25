//! Lowering the IR to Cranelift: one straight-line function per method of the model.
//!
//! Every function walks the IR's forces, rows and terms in the order `DynamicModel` walks them
//! and does the same floating-point operations in the same order, skipping only products by an
//! exact 1 (a missing parameter, a plain factor or variable), so that the two agree to rounding.
//! Each value is loaded or computed once (the code is one basic block, so an SSA value defined
//! earlier serves every later use).

use std::collections::HashMap;

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{
    types, FuncRef, InstBuilder, MemFlags, StackSlotData, StackSlotKind, Type, Value,
};
use cranelift_frontend::FunctionBuilder;
use nbm_core::ir::{Factor, Force, Inertial, Ir, Param, Row, Term, Var};

/// What the parameter block passed to the code holds at each index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Slot {
    Param(Param),
    /// 1 / the inertia of a coordinate, as `DynamicModel` stores it.
    InverseInertia(usize),
}

/// The parameter block's layout: every parameter the IR's terms use, and the inverse of every
/// inertia, in a fixed order, so that each method can be compiled on its own.
#[derive(Debug)]
pub(crate) struct Slots {
    order: Vec<Slot>,
    index: HashMap<Slot, usize>,
}

impl Slots {
    pub(crate) fn of_ir(ir: &Ir) -> Slots {
        let mut slots = Slots {
            order: Vec::new(),
            index: HashMap::new(),
        };
        let mut add = |slot: Slot| {
            if !slots.index.contains_key(&slot) {
                slots.index.insert(slot, slots.order.len());
                slots.order.push(slot);
            }
        };
        for coord in 0..ir.dof() {
            add(Slot::Param(Param::Inertia(coord)));
            add(Slot::InverseInertia(coord));
        }
        let switch_terms = (0..ir.switches.len()).flat_map(|k| ir.compression_terms(k));
        let terms = ir
            .rows
            .iter()
            .flat_map(|row| ir.row_terms(row))
            .chain(ir.forces().into_iter().flat_map(|f| ir.force_terms(f)))
            .chain(switch_terms);
        for term in terms {
            if let Some(param) = term.param {
                add(Slot::Param(param));
            }
            if let Var::Constant(param) = term.var {
                add(Slot::Param(param));
            }
        }
        for force in ir.forces() {
            if let Some((stiffness, damping)) = ir.spring(force) {
                add(Slot::Param(stiffness));
                add(Slot::Param(damping));
            }
        }
        slots
    }

    pub(crate) fn order(&self) -> &[Slot] {
        &self.order
    }

    fn of(&self, slot: Slot) -> usize {
        self.index[&slot]
    }
}

/// What the lift callback writes for a cam: Π, Π′, Π″, Π‴ at its station's angle.
pub(crate) const LIFT_VALUES: usize = 4;
/// What the drive callback writes: the drive torque and its partials in the angle and the speed.
pub(crate) const DRIVE_VALUES: usize = 3;

/// The runtime functions the code calls, as the function being lowered refers to them.
pub(crate) struct Callbacks {
    /// `(model, cam, angle, order, out)`: cam `cam`'s position function and its derivatives
    /// up to `order`.
    pub lift: FuncRef,
    /// `(model, t, angle, speed, out)`: the drive torque and its partials.
    pub drive: FuncRef,
}

/// A value read from memory, once per row of the equations that uses it: values kept in
/// registers across the whole function would cost the register allocator far more than loading
/// them again.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Load {
    Slot(usize),
    /// Value `index` written by a callback at `address`.
    Callback {
        address: Value,
        index: usize,
    },
    Q(usize),
    Qd(usize),
    Qdd(usize),
}

/// The three matrices of the Jacobians, in the order of their output pointers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Jacobian {
    Q,
    Qd,
    Qdd,
}

/// The pointers a function receives, as values of its entry block.
pub(crate) struct Pointers {
    /// The model, passed through to the callbacks.
    pub model: Value,
    pub params: Value,
    pub t: Value,
    pub q: Value,
    pub qd: Value,
    /// Given to `residual` and `jacobians`, written by `acceleration`.
    pub qdd: Option<Value>,
}

/// Lowers one function of the model into `b`.
pub(crate) struct Lowerer<'a, 'b> {
    ir: &'a Ir,
    b: FunctionBuilder<'b>,
    slots: &'a Slots,
    pointers: Pointers,
    callbacks: Callbacks,
    pointer_type: Type,
    /// The highest derivative of a cam's position function this function reads.
    cam_order: usize,
    /// Per cam, where its lift callback wrote, once called where the cam is first needed: a
    /// function evaluates only the cams it uses.
    lifts: HashMap<usize, Value>,
    drive: Option<Value>,
    /// The values loaded for the current row ([`Lowerer::next_row`]).
    loaded: HashMap<Load, Value>,
    /// Each force once, computed where a row first needs it.
    forces: HashMap<Force, Value>,
    gates: HashMap<usize, Value>,
}

const F64: Type = types::F64;

impl<'a, 'b> Lowerer<'a, 'b> {
    pub(crate) fn new(
        ir: &'a Ir,
        b: FunctionBuilder<'b>,
        slots: &'a Slots,
        pointers: Pointers,
        callbacks: Callbacks,
        pointer_type: Type,
    ) -> Lowerer<'a, 'b> {
        Lowerer {
            ir,
            b,
            slots,
            pointers,
            callbacks,
            pointer_type,
            cam_order: 3,
            lifts: HashMap::new(),
            drive: None,
            loaded: HashMap::new(),
            forces: HashMap::new(),
            gates: HashMap::new(),
        }
    }

    /// The lowering of a function that reads the cams' position functions up to derivative
    /// `order` only.
    pub(crate) fn with_cam_order(self, order: usize) -> Self {
        Lowerer {
            cam_order: order,
            ..self
        }
    }

    /// A stack buffer of `values` numbers, and its address.
    fn buffer(&mut self, values: usize) -> Value {
        let bytes = u32::try_from(8 * values).expect("a small buffer");
        let slot = self.b.create_sized_stack_slot(StackSlotData::new(
            StackSlotKind::ExplicitSlot,
            bytes,
            3,
        ));
        self.b.ins().stack_addr(self.pointer_type, slot, 0)
    }

    pub(crate) fn finish(mut self, returns: &[Value]) {
        self.b.ins().return_(returns);
        self.b.seal_all_blocks();
        self.b.finalize();
    }

    /// Starts a row: what it loads is loaded anew.
    fn next_row(&mut self) {
        self.loaded.clear();
    }

    fn load(&mut self, what: Load) -> Value {
        if let Some(&value) = self.loaded.get(&what) {
            return value;
        }
        let (base, index) = match what {
            Load::Slot(i) => (self.pointers.params, i),
            Load::Callback { address, index } => (address, index),
            Load::Q(i) => (self.pointers.q, i),
            Load::Qd(i) => (self.pointers.qd, i),
            // In `acceleration`, q̈ is the output: a follower reads its station's, written before.
            Load::Qdd(i) => (self.pointers.qdd.expect("a function given q̈"), i),
        };
        let value = self
            .b
            .ins()
            .load(F64, MemFlags::trusted(), base, offset(index));
        self.loaded.insert(what, value);
        value
    }

    fn store(&mut self, base: Value, index: usize, value: Value) {
        self.b
            .ins()
            .store(MemFlags::trusted(), value, base, offset(index));
    }

    fn constant(&mut self, x: f64) -> Value {
        self.b.ins().f64const(x)
    }

    fn mul(&mut self, a: Value, b: Value) -> Value {
        self.b.ins().fmul(a, b)
    }

    fn add(&mut self, a: Value, b: Value) -> Value {
        self.b.ins().fadd(a, b)
    }

    /// `a × b` where a missing factor is an exact 1.
    fn times(&mut self, a: Option<Value>, b: Option<Value>) -> Option<Value> {
        match (a, b) {
            (Some(a), Some(b)) => Some(self.mul(a, b)),
            (a, b) => a.or(b),
        }
    }

    fn signed(&mut self, negative: bool, value: Value) -> Value {
        if negative {
            self.b.ins().fneg(value)
        } else {
            value
        }
    }

    /// `sum ± value`: a left-to-right sum, as an iterator's `sum` is, grown where each value is
    /// computed (computing them all first would keep them all in registers or on the stack).
    /// Adding `−x` is subtracting `x`, and `(−c) v` is `−(c v)`, to the bit.
    fn accumulate(&mut self, sum: Option<Value>, negative: bool, value: Value) -> Value {
        match sum {
            None => self.signed(negative, value),
            Some(sum) if negative => self.b.ins().fsub(sum, value),
            Some(sum) => self.add(sum, value),
        }
    }

    /// The sum that `accumulate` built, 0 when there was nothing to add.
    fn total(&mut self, sum: Option<Value>) -> Value {
        match sum {
            Some(sum) => sum,
            None => self.constant(0.0),
        }
    }

    fn param(&mut self, param: Param) -> Value {
        let slot = self.slots.of(Slot::Param(param));
        self.load(Load::Slot(slot))
    }

    fn inverse_inertia(&mut self, coord: usize) -> Value {
        let slot = self.slots.of(Slot::InverseInertia(coord));
        self.load(Load::Slot(slot))
    }

    fn q(&mut self, i: usize) -> Value {
        self.load(Load::Q(i))
    }

    fn qd(&mut self, i: usize) -> Value {
        self.load(Load::Qd(i))
    }

    fn qdd(&mut self, i: usize) -> Value {
        self.load(Load::Qdd(i))
    }

    /// Derivative `order` (0 for Π) of cam `cam`'s position function at its station.
    fn lift(&mut self, cam: usize, order: usize) -> Value {
        let address = match self.lifts.get(&cam) {
            Some(&address) => address,
            None => {
                let address = self.buffer(LIFT_VALUES);
                let index = self.b.ins().iconst(self.pointer_type, cam as i64);
                let angle = self.q(self.ir.cam_coord(cam));
                let order = self
                    .b
                    .ins()
                    .iconst(self.pointer_type, self.cam_order as i64);
                let model = self.pointers.model;
                self.b
                    .ins()
                    .call(self.callbacks.lift, &[model, index, angle, order, address]);
                self.lifts.insert(cam, address);
                address
            }
        };
        self.load(Load::Callback {
            address,
            index: order,
        })
    }

    /// The drive torque (0), its partial in the angle (1) and in the speed (2).
    fn drive(&mut self, which: usize) -> Value {
        let address = match self.drive {
            Some(address) => address,
            None => {
                let address = self.buffer(DRIVE_VALUES);
                let (angle, speed) = (self.q(0), self.qd(0));
                let (model, t) = (self.pointers.model, self.pointers.t);
                self.b
                    .ins()
                    .call(self.callbacks.drive, &[model, t, angle, speed, address]);
                self.drive = Some(address);
                address
            }
        };
        self.load(Load::Callback {
            address,
            index: which,
        })
    }

    fn factor(&mut self, factor: Factor) -> Option<Value> {
        match factor {
            Factor::One => None,
            Factor::Lift(c) => Some(self.lift(c, 0)),
            Factor::Slope(c) => Some(self.lift(c, 1)),
            Factor::CurvatureRate(c) => {
                let (d2, rate) = (self.lift(c, 2), self.qd(self.ir.cam_coord(c)));
                Some(self.mul(d2, rate))
            }
            Factor::Drive => Some(self.drive(0)),
        }
    }

    /// What a variable is, or None for the exact 1 of a forcing term.
    fn variable(&mut self, var: Var) -> Option<Value> {
        match var {
            Var::Acc(i) => Some(self.qdd(i)),
            Var::Vel(i) => Some(self.qd(i)),
            Var::Pos(i) => Some(self.q(i)),
            Var::One => None,
            Var::Constant(param) => Some(self.param(param)),
        }
    }

    /// A term's coefficient: everything but its variable and its gate, with its sign.
    fn coefficient(&mut self, term: &Term) -> Value {
        let param = term.param.map(|p| self.param(p));
        let factor = self.factor(term.factor);
        let value = match self.times(param, factor) {
            Some(value) => value,
            None => self.constant(1.0),
        };
        self.signed(term.negative, value)
    }

    /// A term without its sign.
    fn magnitude(&mut self, term: &Term) -> Value {
        let param = term.param.map(|p| self.param(p));
        let factor = self.factor(term.factor);
        let coefficient = match self.times(param, factor) {
            Some(value) => value,
            None => self.constant(1.0),
        };
        let variable = self.variable(term.var);
        self.times(Some(coefficient), variable)
            .expect("a coefficient")
    }

    fn terms(&mut self, terms: &[Term]) -> Value {
        let mut sum = None;
        for term in terms {
            let value = self.magnitude(term);
            sum = Some(self.accumulate(sum, term.negative, value));
        }
        self.total(sum)
    }

    /// The element force of `force` (not the drive) before any law.
    fn element_force(&mut self, force: Force) -> Value {
        let terms = self.ir.force_terms(force);
        self.terms(&terms)
    }

    /// Unilateral element `switch`'s compression δ and its spring's force `c δ`.
    fn compression(&mut self, switch: usize) -> (Value, Value) {
        let terms = self.ir.compression_terms(switch);
        let compression = self.terms(&terms);
        let element = self.ir.switches[switch].element;
        let (stiffness, _) = self.ir.spring(element).expect("a switch is elastic");
        let c = self.param(stiffness);
        (compression, self.mul(c, compression))
    }

    /// Whether a unilateral element with spring force `spring` and element force `force`
    /// transmits it: both positive.
    fn engaged(&mut self, spring: Value, force: Value) -> Value {
        let zero = self.constant(0.0);
        let pushes = self.b.ins().fcmp(FloatCC::GreaterThan, spring, zero);
        let compressed = self.b.ins().fcmp(FloatCC::GreaterThan, force, zero);
        self.b.ins().band(pushes, compressed)
    }

    /// The engagement (1 or 0) of unilateral element `switch`.
    fn gate(&mut self, switch: usize) -> Value {
        if let Some(&gate) = self.gates.get(&switch) {
            return gate;
        }
        let (_, spring) = self.compression(switch);
        let force = self.element_force(self.ir.switches[switch].element);
        let engaged = self.engaged(spring, force);
        let (one, zero) = (self.constant(1.0), self.constant(0.0));
        let gate = self.b.ins().select(engaged, one, zero);
        self.gates.insert(switch, gate);
        gate
    }

    /// The force `force` transmits: a unilateral element's law decides, any other element
    /// transmits its element force.
    fn force(&mut self, force: Force) -> Value {
        if let Some(&value) = self.forces.get(&force) {
            return value;
        }
        let value = match force {
            Force::Drive => self.drive(0),
            _ => {
                let element = self.element_force(force);
                match self.ir.switch_of(force) {
                    Some(switch) => {
                        let (_, spring) = self.compression(switch);
                        let engaged = self.engaged(spring, element);
                        let zero = self.constant(0.0);
                        self.b.ins().select(engaged, element, zero)
                    }
                    None => element,
                }
            }
        };
        self.forces.insert(force, value);
        value
    }

    /// `Σ ± force` of a row: the residual without its inertial part; with every sign flipped
    /// when `negated`, which is `−Σ` to the bit.
    fn row_force_sum(&mut self, row: &Row, negated: bool) -> Value {
        let mut sum = None;
        for usage in &row.forces {
            let force = self.force(usage.force);
            let slope = usage.through_cam.map(|c| self.lift(c, 1));
            let value = self.times(Some(force), slope).expect("a force");
            sum = Some(self.accumulate(sum, usage.negative != negated, value));
        }
        self.total(sum)
    }

    /// `Π′ φ̈ + Π″ φ̇²` of cam `cam`, with φ̈ given.
    fn lift_acceleration(&mut self, cam: usize, phi_acc: Value) -> Value {
        let phi = self.ir.cam_coord(cam);
        let (d1, d2, rate) = (self.lift(cam, 1), self.lift(cam, 2), self.qd(phi));
        let along = self.mul(d1, phi_acc);
        let d2_rate = self.mul(d2, rate);
        let centripetal = self.mul(d2_rate, rate);
        self.add(along, centripetal)
    }

    /// `qdd = M⁻¹ (…)` by forward substitution on the lower-triangular Mj: the shaft and bending
    /// rows first, then the followers, which need their cam station's acceleration.
    pub(crate) fn acceleration(mut self) {
        let out = self.pointers.qdd.expect("acceleration writes q̈");
        let ir = self.ir;
        for pass_followers in [false, true] {
            for (i, row) in ir.rows.iter().enumerate() {
                self.next_row();
                let follower = match row.inertial {
                    Inertial::Plain => None,
                    Inertial::Follower { cam } => Some(cam),
                };
                if follower.is_some() != pass_followers {
                    continue;
                }
                let minus = self.row_force_sum(row, true);
                let inverse = self.inverse_inertia(i);
                let mut value = self.mul(minus, inverse);
                if let Some(cam) = follower {
                    let phi_acc = self.qdd(ir.cam_coord(cam));
                    let lift = self.lift_acceleration(cam, phi_acc);
                    value = self.b.ins().fsub(value, lift);
                }
                self.store(out, i, value);
            }
        }
        self.finish(&[]);
    }

    /// `r = Mj q̈ + … − Feq`, row by row.
    pub(crate) fn residual(mut self, out: Value) {
        let ir = self.ir;
        for (i, row) in ir.rows.iter().enumerate() {
            self.next_row();
            let own = self.qdd(i);
            let acceleration = match row.inertial {
                Inertial::Plain => own,
                Inertial::Follower { cam } => {
                    let phi_acc = self.qdd(ir.cam_coord(cam));
                    let lift = self.lift_acceleration(cam, phi_acc);
                    self.add(lift, own)
                }
            };
            let inertia = self.param(Param::Inertia(i));
            let inertial = self.mul(inertia, acceleration);
            let sum = self.row_force_sum(row, false);
            let value = self.add(inertial, sum);
            self.store(out, i, value);
        }
        self.finish(&[]);
    }

    /// The Jacobians' structural nonzeros into `outputs` (∂r/∂q, ∂r/∂q̇, ∂r/∂q̈, column-major
    /// N × N, zero elsewhere: the caller clears them), each row's stored once it is summed.
    pub(crate) fn jacobians(mut self, outputs: [Value; 3]) {
        let ir = self.ir;
        let n = ir.dof();
        for (i, row) in ir.rows.iter().enumerate() {
            self.next_row();
            // Row i's entries (matrix, column) in the order first reached, with their sums.
            let mut sums: Vec<((Jacobian, usize), Value)> = Vec::new();
            let mut add = |this: &mut Self, entry: (Jacobian, usize), value: Value| match sums
                .iter_mut()
                .find(|(e, _)| *e == entry)
            {
                Some((_, sum)) => *sum = this.add(*sum, value),
                None => sums.push((entry, value)),
            };
            for term in ir.row_terms(row) {
                let gate = term.gate.map(|g| self.gate(g));
                let coefficient = self.coefficient(&term);
                let c = self.times(gate, Some(coefficient)).expect("a coefficient");
                match term.var {
                    Var::Acc(j) => add(&mut self, (Jacobian::Qdd, j), c),
                    Var::Vel(j) => add(&mut self, (Jacobian::Qd, j), c),
                    Var::Pos(j) => add(&mut self, (Jacobian::Q, j), c),
                    Var::One | Var::Constant(_) => {}
                }
                if term.factor == Factor::One {
                    continue;
                }
                // The derivative through the kinematic factor: its sign, gate, parameter and
                // variable times the factor's derivative.
                let param = term.param.map(|p| self.param(p));
                let variable = self.variable(term.var);
                let unsigned = self.times(gate, param);
                let unsigned = self.times(unsigned, variable);
                let scale = match unsigned {
                    Some(value) => self.signed(term.negative, value),
                    None => self.constant(if term.negative { -1.0 } else { 1.0 }),
                };
                match term.factor {
                    Factor::One => {}
                    Factor::Lift(cam) | Factor::Slope(cam) => {
                        let order = if matches!(term.factor, Factor::Lift(_)) {
                            1
                        } else {
                            2
                        };
                        let derivative = self.lift(cam, order);
                        let value = self.mul(scale, derivative);
                        add(&mut self, (Jacobian::Q, ir.cam_coord(cam)), value);
                    }
                    Factor::CurvatureRate(cam) => {
                        let phi = ir.cam_coord(cam);
                        let (d2, d3, rate) = (self.lift(cam, 2), self.lift(cam, 3), self.qd(phi));
                        let scaled = self.mul(scale, d3);
                        let along_angle = self.mul(scaled, rate);
                        add(&mut self, (Jacobian::Q, phi), along_angle);
                        let along_speed = self.mul(scale, d2);
                        add(&mut self, (Jacobian::Qd, phi), along_speed);
                    }
                    Factor::Drive => {
                        let (d_angle, d_speed) = (self.drive(1), self.drive(2));
                        let along_angle = self.mul(scale, d_angle);
                        add(&mut self, (Jacobian::Q, 0), along_angle);
                        let along_speed = self.mul(scale, d_speed);
                        add(&mut self, (Jacobian::Qd, 0), along_speed);
                    }
                }
            }
            for ((matrix, j), sum) in sums {
                self.store(outputs[matrix as usize], j * n + i, sum);
            }
        }
        self.finish(&[]);
    }

    /// The total mechanical energy, returned.
    pub(crate) fn energy(mut self) {
        let ir = self.ir;
        let l = &ir.layout;
        let half = self.constant(0.5);
        let mut energy = self.constant(0.0);
        for (i, row) in ir.rows.iter().enumerate() {
            self.next_row();
            let own = self.qd(i);
            let v = match row.inertial {
                Inertial::Plain => own,
                Inertial::Follower { cam } => {
                    let (d1, rate) = (self.lift(cam, 1), self.qd(ir.cam_coord(cam)));
                    let along = self.mul(d1, rate);
                    self.add(along, own)
                }
            };
            let inertia = self.param(Param::Inertia(i));
            let half_inertia = self.mul(half, inertia);
            let momentum = self.mul(half_inertia, v);
            let kinetic = self.mul(momentum, v);
            energy = self.add(energy, kinetic);
        }
        for force in ir.forces() {
            self.next_row();
            let potential = if let Some(switch) = ir.switch_of(force) {
                // A unilateral element stores energy only while compressed.
                let (compression, spring) = self.compression(switch);
                let zero = self.constant(0.0);
                let compressed = self.b.ins().fcmp(FloatCC::GreaterThan, compression, zero);
                let positive = self.b.ins().select(compressed, compression, zero);
                let half_spring = self.mul(half, spring);
                self.mul(half_spring, positive)
            } else {
                match force {
                    Force::Drive | Force::Seat(_) => continue,
                    Force::Shaft(_) | Force::Chain(_) | Force::Additional(_) => {
                        let (Some((stiffness, _)), Some(ends)) = (ir.spring(force), ir.ends(force))
                        else {
                            continue;
                        };
                        let from = match ends.from {
                            Some(from) => self.q(from),
                            None => self.constant(0.0),
                        };
                        let to = self.q(ends.to);
                        let d = self.b.ins().fsub(from, to);
                        let k = self.param(stiffness);
                        let half_k = self.mul(half, k);
                        let half_kd = self.mul(half_k, d);
                        self.mul(half_kd, d)
                    }
                    Force::Closing(i) => {
                        let main = &l.mains[i];
                        let (lift, y) = (self.lift(main.cam, 0), self.q(main.coord));
                        let x = self.add(lift, y);
                        let c = self.param(Param::ClosingStiffness(i));
                        let g = self.param(Param::ClosingForce(i));
                        let half_c = self.mul(half, c);
                        let half_cx = self.mul(half_c, x);
                        let sum = self.add(half_cx, g);
                        self.mul(sum, x)
                    }
                    Force::Bending(b) => {
                        let mut sum = None;
                        for (m, other) in l.bendings.iter().enumerate() {
                            let k = self.param(Param::BendingStiffness(b, m));
                            let w = self.q(other.coord);
                            let kw = self.mul(k, w);
                            sum = Some(self.accumulate(sum, false, kw));
                        }
                        let kw = self.total(sum);
                        let w = self.q(l.bendings[b].coord);
                        let half_w = self.mul(half, w);
                        self.mul(half_w, kw)
                    }
                }
            };
            energy = self.add(energy, potential);
        }
        self.finish(&[energy]);
    }
}

impl Lowerer<'_, '_> {
    /// The contact force of cam `cam`: what its law transmits of the element's force, returned.
    pub(crate) fn contact_force(mut self, cam: usize) {
        let force = self.force(self.ir.contacts[cam].element);
        self.finish(&[force]);
    }

    /// The state of unilateral element `switch` into `out`: its compression, the compression's
    /// rate, its spring's force, and its element force before the law.
    pub(crate) fn engagement(mut self, switch: usize, out: Value) {
        let (compression, spring) = self.compression(switch);
        let rate_terms = self.ir.compression_rate_terms(switch);
        let rate = self.terms(&rate_terms);
        let force = self.element_force(self.ir.switches[switch].element);
        for (index, value) in [compression, rate, spring, force].into_iter().enumerate() {
            self.store(out, index, value);
        }
        self.finish(&[]);
    }
}

/// The byte offset of f64 number `index`.
fn offset(index: usize) -> i32 {
    i32::try_from(8 * index).expect("a model of bounded size")
}
