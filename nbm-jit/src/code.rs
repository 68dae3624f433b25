//! The machine code of one model structure: each method compiled by Cranelift on first use,
//! and the layout of the parameter block they read.

use std::fmt;
use std::mem::ManuallyDrop;
use std::slice;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use cranelift_codegen::ir::{types, AbiParam, InstBuilder, Signature, Type, UserFuncName};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{default_libcall_names, Linkage, Module};
use nbm_core::ir::{Ir, Param};
use nbm_runtime::position::Order;
use nbm_runtime::{DynamicModel, Engagement};

use crate::lower::{Callbacks, Lowerer, Pointers, Slot, Slots, DRIVE_VALUES, LIFT_VALUES};
use crate::JitError;

type AccelerationFn =
    unsafe extern "C" fn(*const DynamicModel, *const f64, f64, *const f64, *const f64, *mut f64);
type ResidualFn = unsafe extern "C" fn(
    *const DynamicModel,
    *const f64,
    f64,
    *const f64,
    *const f64,
    *const f64,
    *mut f64,
);
type JacobiansFn = unsafe extern "C" fn(
    *const DynamicModel,
    *const f64,
    f64,
    *const f64,
    *const f64,
    *const f64,
    *mut f64,
    *mut f64,
    *mut f64,
);
/// The energy and the contact forces: one number of `(q, q̇)`.
type ScalarFn =
    unsafe extern "C" fn(*const DynamicModel, *const f64, *const f64, *const f64) -> f64;
type EngagementFn =
    unsafe extern "C" fn(*const DynamicModel, *const f64, *const f64, *const f64, *mut f64);

/// One compiled method: the machine code of each of its functions, and the module whose memory
/// holds them.
struct Function {
    addresses: Vec<*const u8>,
    module: ManuallyDrop<JITModule>,
}

// SAFETY: after `finalize_definitions` the module is never used again but to free its memory in
// `drop`; the code it holds is immutable, reads only what each call is given, and keeps no state,
// so calls from any number of threads at once are sound.
unsafe impl Send for Function {}
unsafe impl Sync for Function {}

impl Drop for Function {
    fn drop(&mut self) {
        // SAFETY: the only pointers into this memory are `addresses`, gone with `self`.
        unsafe { ManuallyDrop::take(&mut self.module).free_memory() }
    }
}

/// The methods of every model with one IR (its structure; the parameter values are read at
/// each call from the block laid out by `slots`). A method is compiled the first time it is
/// called: a simulation never pays for the Jacobians it does not use.
pub(crate) struct Code {
    pub(crate) ir: Ir,
    slots: Slots,
    faults: Faults,
    /// Per method, in the order of [`Method::ALL`].
    functions: [OnceLock<Result<Function, JitError>>; 6],
    /// Nanoseconds spent compiling, all methods together.
    compiling: AtomicU64,
}

impl fmt::Debug for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let compiled: Vec<&str> = Method::ALL
            .into_iter()
            .filter(|&m| matches!(self.functions[m as usize].get(), Some(Ok(_))))
            .map(Method::name)
            .collect();
        f.debug_struct("Code")
            .field("dof", &self.ir.dof())
            .field("slots", &self.slots.order().len())
            .field("compiled", &compiled)
            .finish_non_exhaustive()
    }
}

/// Writes cam `cam`'s position function and its derivatives at `angle` to `out`, up to the
/// derivative `order` (1 to 3; NaN above it), as the interpreter's cams give them.
///
/// # Safety
/// `model` is the model whose IR the calling code was compiled from, `cam` one of its cams, and
/// `out` has room for `LIFT_VALUES` numbers.
unsafe extern "C" fn lift(
    model: *const DynamicModel,
    cam: usize,
    angle: f64,
    order: usize,
    out: *mut f64,
) {
    let order = match order {
        1 => Order::Velocity,
        2 => Order::Acceleration,
        _ => Order::Jerk,
    };
    let lift = (*model).cams()[cam].eval_to(angle, order);
    slice::from_raw_parts_mut(out, LIFT_VALUES)
        .copy_from_slice(&[lift.value, lift.d1, lift.d2, lift.d3]);
}

/// Writes the drive torque at `(t, angle, speed)` and its partials to `out`.
///
/// # Safety
/// `model` is a model, and `out` has room for `DRIVE_VALUES` numbers.
unsafe extern "C" fn drive(
    model: *const DynamicModel,
    t: f64,
    angle: f64,
    speed: f64,
    out: *mut f64,
) {
    let torque = (*model).drive().torque(t, angle, speed);
    slice::from_raw_parts_mut(out, DRIVE_VALUES).copy_from_slice(&[
        torque.value,
        torque.d_angle,
        torque.d_speed,
    ]);
}

/// The most terms (over all rows) a model may have to be compiled. Compiling `acceleration`
/// costs about 55k instructions a term (callgrind: 64 M for the 16-BM's 1,170 terms, some 20
/// ms); at this limit it takes about a second, which a few revolutions of such a model repay.
const TERM_LIMIT: usize = 20_000;

/// `Err(TooLarge)` where `ir` has more than `limit` terms.
pub(crate) fn within(ir: &Ir, limit: usize) -> Result<(), JitError> {
    let terms: usize = ir.rows.iter().map(|row| ir.row_terms(row).len()).sum();
    if terms > limit {
        return Err(JitError::TooLarge { terms, limit });
    }
    Ok(())
}

const LIFT: &str = "nbm_lift";
const DRIVE: &str = "nbm_drive";

/// What is compiled: the four methods of the equations, one function each, and the contact
/// force and the engagement, one function per cam and per unilateral element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Method {
    Acceleration,
    Residual,
    Jacobians,
    Energy,
    ContactForce,
    Engagement,
}

impl Method {
    const ALL: [Method; 6] = [
        Method::Acceleration,
        Method::Residual,
        Method::Jacobians,
        Method::Energy,
        Method::ContactForce,
        Method::Engagement,
    ];

    fn name(self) -> &'static str {
        match self {
            Method::Acceleration => "acceleration",
            Method::Residual => "residual",
            Method::Jacobians => "jacobians",
            Method::Energy => "energy",
            Method::ContactForce => "contact_force",
            Method::Engagement => "engagement",
        }
    }

    /// How many functions the method is.
    fn parts(self, ir: &Ir) -> usize {
        match self {
            Method::ContactForce => ir.contacts.len(),
            Method::Engagement => ir.switches.len(),
            _ => 1,
        }
    }

    /// The highest derivative of the cams' position functions the method uses: Π‴ enters only
    /// the Jacobians, Π″ the equations, Π′ the energy and the contact elements.
    fn cam_order(self) -> usize {
        match self {
            Method::Jacobians => 3,
            Method::Acceleration | Method::Residual => 2,
            Method::Energy | Method::ContactForce | Method::Engagement => 1,
        }
    }

    /// Whether the method is a function of time (takes `t` after the parameter block).
    fn timed(self) -> bool {
        matches!(
            self,
            Method::Acceleration | Method::Residual | Method::Jacobians
        )
    }

    /// After the model and the parameter block: t where [`Method::timed`], then q, q̇, and the
    /// method's other vectors and outputs.
    fn signature(self, module: &JITModule) -> Signature {
        let pointer = module.target_config().pointer_type();
        let mut signature = module.make_signature();
        let mut push = |ty: Type, count: usize| {
            for _ in 0..count {
                signature.params.push(AbiParam::new(ty));
            }
        };
        push(pointer, 2);
        if self.timed() {
            push(types::F64, 1);
        }
        push(
            pointer,
            match self {
                Method::Acceleration => 3,
                Method::Residual => 4,
                Method::Jacobians => 6,
                Method::Energy | Method::ContactForce => 2,
                Method::Engagement => 3,
            },
        );
        if matches!(self, Method::Energy | Method::ContactForce) {
            signature.returns.push(AbiParam::new(types::F64));
        }
        signature
    }
}

/// Where compiling can be made to fail, to test the fallback.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Faults {
    pub(crate) fail_to_compile: bool,
    /// Fails every method but `acceleration`, which compiles with the model.
    pub(crate) fail_on_first_use: bool,
}

/// Compiles `method` of `ir`'s models into a module of its own.
fn compile(ir: &Ir, slots: &Slots, method: Method, faults: Faults) -> Result<Function, JitError> {
    let failed = |what: &str, e: &dyn fmt::Display| {
        JitError::Compile(format!("{} ({what}): {e}", method.name()))
    };
    if faults.fail_to_compile || (faults.fail_on_first_use && method != Method::Acceleration) {
        return Err(JitError::Compile("a failure injected by a test".into()));
    }
    let mut flags = settings::builder();
    // No optimisation passes: the lowering already computes each value once, and on the 16-BM
    // they made compiling 1.6× dearer and the code slower (6.2k instructions an acceleration
    // against 4.3k, by callgrind). The IR verifier runs in debug builds, which the tests use.
    let verify = if cfg!(debug_assertions) {
        "true"
    } else {
        "false"
    };
    for (flag, value) in [
        ("opt_level", "none"),
        ("enable_verifier", verify),
        ("use_colocated_libcalls", "false"),
        ("is_pic", "false"),
    ] {
        flags
            .set(flag, value)
            .map_err(|e| failed("the code generator's settings", &e))?;
    }
    let isa = cranelift_native::builder()
        .map_err(|e| failed("this machine", &e))?
        .finish(settings::Flags::new(flags))
        .map_err(|e| failed("this machine", &e))?;
    let mut builder = JITBuilder::with_isa(isa, default_libcall_names());
    builder.symbol(LIFT, lift as *const u8);
    builder.symbol(DRIVE, drive as *const u8);
    let mut module = JITModule::new(builder);
    let pointer = module.target_config().pointer_type();
    let mut import = |name: &str, params: &[Type]| {
        let mut signature = module.make_signature();
        for &ty in params {
            signature.params.push(AbiParam::new(ty));
        }
        module
            .declare_function(name, Linkage::Import, &signature)
            .map_err(|e| failed("a callback", &e))
    };
    let lift_id = import(LIFT, &[pointer, pointer, types::F64, pointer, pointer])?;
    let drive_id = import(
        DRIVE,
        &[pointer, types::F64, types::F64, types::F64, pointer],
    )?;

    let signature = method.signature(&module);
    let mut context = module.make_context();
    let mut builder_context = FunctionBuilderContext::new();
    let mut ids = Vec::new();
    for part in 0..method.parts(ir) {
        let id = module
            .declare_function(
                &format!("{}{part}", method.name()),
                Linkage::Local,
                &signature,
            )
            .map_err(|e| failed("its declaration", &e))?;
        context.func.signature = signature.clone();
        context.func.name = UserFuncName::user(0, id.as_u32());
        {
            let mut b = FunctionBuilder::new(&mut context.func, &mut builder_context);
            let entry = b.create_block();
            b.append_block_params_for_function_params(entry);
            b.switch_to_block(entry);
            let args = b.block_params(entry).to_vec();
            let callbacks = Callbacks {
                lift: module.declare_func_in_func(lift_id, b.func),
                drive: module.declare_func_in_func(drive_id, b.func),
            };
            let (t, vectors) = if method.timed() {
                (args[2], &args[3..])
            } else {
                // What the drive gives at rest, as the interpreter takes it there.
                (b.ins().f64const(0.0), &args[2..])
            };
            let pointers = Pointers {
                model: args[0],
                params: args[1],
                t,
                q: vectors[0],
                qd: vectors[1],
                qdd: matches!(
                    method,
                    Method::Acceleration | Method::Residual | Method::Jacobians
                )
                .then(|| vectors[2]),
            };
            let lowerer = Lowerer::new(ir, b, slots, pointers, callbacks, pointer)
                .with_cam_order(method.cam_order());
            match method {
                Method::Acceleration => lowerer.acceleration(),
                Method::Residual => lowerer.residual(vectors[3]),
                Method::Jacobians => lowerer.jacobians([vectors[3], vectors[4], vectors[5]]),
                Method::Energy => lowerer.energy(),
                Method::ContactForce => lowerer.contact_force(part),
                Method::Engagement => lowerer.engagement(part, vectors[2]),
            }
        }
        module
            .define_function(id, &mut context)
            .map_err(|e| failed("its code", &e))?;
        module.clear_context(&mut context);
        ids.push(id);
    }
    module
        .finalize_definitions()
        .map_err(|e| failed("linking", &e))?;
    Ok(Function {
        addresses: ids
            .into_iter()
            .map(|id| module.get_finalized_function(id))
            .collect(),
        module: ManuallyDrop::new(module),
    })
}

impl Code {
    /// The code of `ir`'s models, with `acceleration`, which every run needs, compiled now:
    /// a machine where Cranelift cannot compile shows it here.
    pub(crate) fn new(ir: &Ir, faults: Faults) -> Result<Code, JitError> {
        within(ir, TERM_LIMIT)?;
        let code = Code {
            ir: ir.clone(),
            slots: Slots::of_ir(ir),
            faults,
            functions: Default::default(),
            compiling: AtomicU64::new(0),
        };
        match code.compiled(Method::Acceleration) {
            Ok(_) => Ok(code),
            Err(e) => Err(e.clone()),
        }
    }

    /// The compiled `method`, compiled now if it was not.
    fn compiled(&self, method: Method) -> &Result<Function, JitError> {
        self.functions[method as usize].get_or_init(|| {
            let started = Instant::now();
            let compiled = compile(&self.ir, &self.slots, method, self.faults);
            let nanos = u64::try_from(started.elapsed().as_nanos()).unwrap_or(u64::MAX);
            self.compiling.fetch_add(nanos, Ordering::Relaxed);
            compiled
        })
    }

    /// Function `part` of `method`; None where it cannot be compiled or is out of range.
    fn function(&self, method: Method, part: usize) -> Option<*const u8> {
        let compiled = self.compiled(method).as_ref().ok()?;
        compiled.addresses.get(part).copied()
    }

    /// Compiles every method not compiled yet; the first failure.
    pub(crate) fn compile_all(&self) -> Result<(), JitError> {
        for method in Method::ALL {
            if let Err(e) = self.compiled(method) {
                return Err(e.clone());
            }
        }
        Ok(())
    }

    /// The time spent compiling so far.
    pub(crate) fn compile_time(&self) -> Duration {
        Duration::from_nanos(self.compiling.load(Ordering::Relaxed))
    }

    /// The parameter block of `model` (whose IR is this code's).
    pub(crate) fn parameters(&self, model: &DynamicModel) -> Vec<f64> {
        self.slots
            .order()
            .iter()
            .map(|slot| match *slot {
                Slot::Param(param) => model.parameter(param),
                Slot::InverseInertia(coord) => 1.0 / model.parameter(Param::Inertia(coord)),
            })
            .collect()
    }

    fn check(&self, model: &DynamicModel, params: &[f64], vectors: &[&[f64]]) {
        let n = self.ir.dof();
        assert!(
            model.dof() == n
                && params.len() == self.slots.order().len()
                && vectors.iter().all(|v| v.len() == n),
            "nbm-jit: the model's compiled code takes vectors of its {n} coordinates"
        );
    }

    /// Each method runs the compiled code and returns true, or returns false where the method
    /// could not be compiled (the caller then interprets it).
    pub(crate) fn acceleration(
        &self,
        model: &DynamicModel,
        params: &[f64],
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> bool {
        self.check(model, params, &[q, qd, qdd]);
        let Some(address) = self.function(Method::Acceleration, 0) else {
            return false;
        };
        // SAFETY: the function was compiled with this signature from this IR, which `model`
        // has; `check` verified every length the code assumes.
        unsafe {
            let f = std::mem::transmute::<*const u8, AccelerationFn>(address);
            f(
                model,
                params.as_ptr(),
                t,
                q.as_ptr(),
                qd.as_ptr(),
                qdd.as_mut_ptr(),
            );
        }
        true
    }

    #[allow(clippy::too_many_arguments)]
    pub(crate) fn residual(
        &self,
        model: &DynamicModel,
        params: &[f64],
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        r: &mut [f64],
    ) -> bool {
        self.check(model, params, &[q, qd, qdd, r]);
        let Some(address) = self.function(Method::Residual, 0) else {
            return false;
        };
        // SAFETY: as in `acceleration`.
        unsafe {
            let f = std::mem::transmute::<*const u8, ResidualFn>(address);
            let (q, qd, qdd) = (q.as_ptr(), qd.as_ptr(), qdd.as_ptr());
            f(model, params.as_ptr(), t, q, qd, qdd, r.as_mut_ptr());
        }
        true
    }

    /// The Jacobians into three zeroed column-major N × N matrices.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn jacobians(
        &self,
        model: &DynamicModel,
        params: &[f64],
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        [dq, dqd, dqdd]: [&mut [f64]; 3],
    ) -> bool {
        self.check(model, params, &[q, qd, qdd]);
        let n = self.ir.dof();
        assert!(
            [&*dq, &*dqd, &*dqdd].iter().all(|m| m.len() == n * n),
            "nbm-jit: the Jacobians are {n} × {n}"
        );
        let Some(address) = self.function(Method::Jacobians, 0) else {
            return false;
        };
        // SAFETY: as in `acceleration`, and each matrix holds N × N values.
        unsafe {
            let f = std::mem::transmute::<*const u8, JacobiansFn>(address);
            let (q, qd, qdd) = (q.as_ptr(), qd.as_ptr(), qdd.as_ptr());
            let outputs = (dq.as_mut_ptr(), dqd.as_mut_ptr(), dqdd.as_mut_ptr());
            f(
                model,
                params.as_ptr(),
                t,
                q,
                qd,
                qdd,
                outputs.0,
                outputs.1,
                outputs.2,
            );
        }
        true
    }

    pub(crate) fn energy(
        &self,
        model: &DynamicModel,
        params: &[f64],
        q: &[f64],
        qd: &[f64],
    ) -> Option<f64> {
        self.scalar(Method::Energy, 0, model, params, q, qd)
    }

    /// The contact force of cam `cam`; None out of range.
    pub(crate) fn contact_force(
        &self,
        model: &DynamicModel,
        params: &[f64],
        cam: usize,
        q: &[f64],
        qd: &[f64],
    ) -> Option<f64> {
        self.scalar(Method::ContactForce, cam, model, params, q, qd)
    }

    /// Function `part` of a method that gives one number of `(q, q̇)`.
    fn scalar(
        &self,
        method: Method,
        part: usize,
        model: &DynamicModel,
        params: &[f64],
        q: &[f64],
        qd: &[f64],
    ) -> Option<f64> {
        self.check(model, params, &[q, qd]);
        let address = self.function(method, part)?;
        // SAFETY: as in `acceleration`.
        unsafe {
            let f = std::mem::transmute::<*const u8, ScalarFn>(address);
            Some(f(model, params.as_ptr(), q.as_ptr(), qd.as_ptr()))
        }
    }

    /// The state of unilateral element `switch`; None out of range.
    pub(crate) fn engagement(
        &self,
        model: &DynamicModel,
        params: &[f64],
        switch: usize,
        q: &[f64],
        qd: &[f64],
    ) -> Option<Engagement> {
        self.check(model, params, &[q, qd]);
        let address = self.function(Method::Engagement, switch)?;
        let mut out = [0.0; 4];
        // SAFETY: as in `acceleration`, and `out` holds the four values written.
        unsafe {
            let f = std::mem::transmute::<*const u8, EngagementFn>(address);
            f(
                model,
                params.as_ptr(),
                q.as_ptr(),
                qd.as_ptr(),
                out.as_mut_ptr(),
            );
        }
        let [compression, rate, spring, force] = out;
        Some(Engagement {
            compression,
            rate,
            spring,
            force,
        })
    }
}
