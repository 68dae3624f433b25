//! The machine code of one model structure: the four methods compiled by Cranelift, and the
//! layout of the parameter block they read.

use std::fmt;
use std::mem::ManuallyDrop;
use std::slice;
use std::time::{Duration, Instant};

use cranelift_codegen::ir::{types, AbiParam, InstBuilder, Signature, Type, UserFuncName};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{default_libcall_names, FuncId, Linkage, Module};
use nbm_core::ir::Ir;
use nbm_runtime::DynamicModel;

use crate::lower::{Lowerer, Pointers, Slot, Slots, DRIVE_VALUES, LIFT_VALUES};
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
type EnergyFn =
    unsafe extern "C" fn(*const DynamicModel, *const f64, *const f64, *const f64) -> f64;

/// The compiled methods of every model with one IR (its structure; the parameter values are
/// read at each call from the block laid out by `slots`).
pub(crate) struct Code {
    pub(crate) ir: Ir,
    pub(crate) slots: Vec<Slot>,
    pub(crate) compile_time: Duration,
    acceleration: AccelerationFn,
    residual: ResidualFn,
    jacobians: JacobiansFn,
    energy: EnergyFn,
    /// Owns the memory the functions live in; freed on drop.
    module: ManuallyDrop<JITModule>,
}

// SAFETY: after `finalize_definitions` the module is never used again but to free its memory in
// `drop`; the code it holds is immutable, reads only what each call is given, and keeps no state,
// so calls from any number of threads at once are sound.
unsafe impl Send for Code {}
unsafe impl Sync for Code {}

impl fmt::Debug for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Code")
            .field("dof", &self.ir.dof())
            .field("slots", &self.slots.len())
            .field("compile_time", &self.compile_time)
            .finish_non_exhaustive()
    }
}

impl Drop for Code {
    fn drop(&mut self) {
        // SAFETY: the function pointers into this memory are fields of `self`, gone with it.
        unsafe { ManuallyDrop::take(&mut self.module).free_memory() }
    }
}

/// Fills the kinematics buffer: each cam's position function and its derivatives at its
/// station's angle, then the drive torque and its partials.
///
/// # Safety
/// `model` is the model whose IR the calling code was compiled from, `q` and `qd` hold its N
/// coordinates, and `out` has room for `kinematics_len` values.
unsafe extern "C" fn kinematics(
    model: *const DynamicModel,
    t: f64,
    q: *const f64,
    qd: *const f64,
    out: *mut f64,
) {
    let model = &*model;
    let n = model.dof();
    let (q, qd) = (slice::from_raw_parts(q, n), slice::from_raw_parts(qd, n));
    let cams = model.cams();
    let out = slice::from_raw_parts_mut(out, LIFT_VALUES * cams.len() + DRIVE_VALUES);
    let (lifts, drive) = out.split_at_mut(LIFT_VALUES * cams.len());
    for ((cam, site), values) in cams
        .iter()
        .zip(&model.layout().cams)
        .zip(lifts.chunks_exact_mut(LIFT_VALUES))
    {
        let lift = cam.eval(q[site.station]);
        values.copy_from_slice(&[lift.value, lift.d1, lift.d2, lift.d3]);
    }
    let torque = model.drive().torque(t, q[0], qd[0]);
    drive.copy_from_slice(&[torque.value, torque.d_angle, torque.d_speed]);
}

const KINEMATICS: &str = "nbm_kinematics";

/// The four functions' names, in the order they are compiled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Method {
    Acceleration,
    Residual,
    Jacobians,
    Energy,
}

impl Method {
    const ALL: [Method; 4] = [
        Method::Acceleration,
        Method::Residual,
        Method::Jacobians,
        Method::Energy,
    ];

    fn name(self) -> &'static str {
        match self {
            Method::Acceleration => "acceleration",
            Method::Residual => "residual",
            Method::Jacobians => "jacobians",
            Method::Energy => "energy",
        }
    }

    /// After the model and the parameter block: t (not for the energy), then q, q̇, and the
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
        if self != Method::Energy {
            push(types::F64, 1);
        }
        push(
            pointer,
            match self {
                Method::Acceleration => 3,
                Method::Residual => 4,
                Method::Jacobians => 6,
                Method::Energy => 2,
            },
        );
        if self == Method::Energy {
            signature.returns.push(AbiParam::new(types::F64));
        }
        signature
    }
}

/// Where compiling can be made to fail, to test the fallback.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Faults {
    pub(crate) fail_to_compile: bool,
}

impl Code {
    /// Compiles the methods of `ir`'s models.
    pub(crate) fn compile(ir: &Ir, faults: Faults) -> Result<Code, JitError> {
        let started = Instant::now();
        let failed = |what: &str, e: &dyn fmt::Display| JitError::Compile(format!("{what}: {e}"));
        if faults.fail_to_compile {
            return Err(JitError::Compile("a failure injected by a test".into()));
        }
        let mut flags = settings::builder();
        // No optimisation passes: the lowering already computes each value once, and they
        // would double the compile time (measured on the 16-BM) for no faster code. The IR
        // verifier runs in debug builds, which the tests use.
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
        builder.symbol(KINEMATICS, kinematics as *const u8);
        let mut module = JITModule::new(builder);
        let pointer = module.target_config().pointer_type();

        let mut kinematics_signature = module.make_signature();
        for ty in [pointer, types::F64, pointer, pointer, pointer] {
            kinematics_signature.params.push(AbiParam::new(ty));
        }
        let kinematics_id = module
            .declare_function(KINEMATICS, Linkage::Import, &kinematics_signature)
            .map_err(|e| failed("the kinematics callback", &e))?;

        let mut slots = Slots::default();
        let mut context = module.make_context();
        let mut builder_context = FunctionBuilderContext::new();
        let mut ids: Vec<FuncId> = Vec::new();
        for (index, method) in Method::ALL.into_iter().enumerate() {
            let signature = method.signature(&module);
            let id = module
                .declare_function(method.name(), Linkage::Local, &signature)
                .map_err(|e| failed(method.name(), &e))?;
            context.func.signature = signature;
            context.func.name = UserFuncName::user(0, index as u32);
            {
                let mut b = FunctionBuilder::new(&mut context.func, &mut builder_context);
                let entry = b.create_block();
                b.append_block_params_for_function_params(entry);
                b.switch_to_block(entry);
                let args = b.block_params(entry).to_vec();
                let callback = module.declare_func_in_func(kinematics_id, b.func);
                let t = match method {
                    Method::Energy => b.ins().f64const(0.0),
                    _ => args[2],
                };
                // The vectors after the model, the parameter block and t.
                let vectors = &args[if method == Method::Energy { 2 } else { 3 }..];
                let pointers = Pointers {
                    model: args[0],
                    params: args[1],
                    t,
                    q: vectors[0],
                    qd: vectors[1],
                    qdd: (method != Method::Energy).then(|| vectors[2]),
                };
                let lowerer = Lowerer::new(ir, b, &mut slots, pointers, callback, pointer);
                match method {
                    Method::Acceleration => lowerer.acceleration(),
                    Method::Residual => lowerer.residual(vectors[3]),
                    Method::Jacobians => lowerer.jacobians([vectors[3], vectors[4], vectors[5]]),
                    Method::Energy => lowerer.energy(),
                }
            }
            module
                .define_function(id, &mut context)
                .map_err(|e| failed(method.name(), &e))?;
            module.clear_context(&mut context);
            ids.push(id);
        }
        module
            .finalize_definitions()
            .map_err(|e| failed("linking", &e))?;
        let address = |method: Method| module.get_finalized_function(ids[method as usize]);
        // SAFETY: each function was compiled with the signature its type states.
        let code = unsafe {
            Code {
                acceleration: std::mem::transmute::<*const u8, AccelerationFn>(address(
                    Method::Acceleration,
                )),
                residual: std::mem::transmute::<*const u8, ResidualFn>(address(Method::Residual)),
                jacobians: std::mem::transmute::<*const u8, JacobiansFn>(address(
                    Method::Jacobians,
                )),
                energy: std::mem::transmute::<*const u8, EnergyFn>(address(Method::Energy)),
                ir: ir.clone(),
                slots: slots.into_order(),
                compile_time: started.elapsed(),
                module: ManuallyDrop::new(module),
            }
        };
        Ok(code)
    }

    /// The parameter block of `model` (whose IR is this code's).
    pub(crate) fn parameters(&self, model: &DynamicModel) -> Vec<f64> {
        self.slots
            .iter()
            .map(|slot| match *slot {
                Slot::Param(param) => model.parameter(param),
                Slot::InverseInertia(coord) => {
                    1.0 / model.parameter(nbm_core::ir::Param::Inertia(coord))
                }
            })
            .collect()
    }

    fn check(&self, model: &DynamicModel, params: &[f64], vectors: &[&[f64]]) {
        let n = self.ir.dof();
        assert!(
            model.dof() == n
                && params.len() == self.slots.len()
                && vectors.iter().all(|v| v.len() == n),
            "nbm-jit: the model's compiled code takes vectors of its {n} coordinates"
        );
    }

    pub(crate) fn acceleration(
        &self,
        model: &DynamicModel,
        params: &[f64],
        t: f64,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) {
        self.check(model, params, &[q, qd, qdd]);
        // SAFETY: `check` verified every length the code assumes, and `model` has this IR.
        unsafe {
            (self.acceleration)(
                model,
                params.as_ptr(),
                t,
                q.as_ptr(),
                qd.as_ptr(),
                qdd.as_mut_ptr(),
            )
        }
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
    ) {
        self.check(model, params, &[q, qd, qdd, r]);
        // SAFETY: as in `acceleration`.
        unsafe {
            (self.residual)(
                model,
                params.as_ptr(),
                t,
                q.as_ptr(),
                qd.as_ptr(),
                qdd.as_ptr(),
                r.as_mut_ptr(),
            )
        }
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
    ) {
        self.check(model, params, &[q, qd, qdd]);
        let n = self.ir.dof();
        assert!(
            [&*dq, &*dqd, &*dqdd].iter().all(|m| m.len() == n * n),
            "nbm-jit: the Jacobians are {n} × {n}"
        );
        // SAFETY: as in `acceleration`, and each matrix holds N × N values.
        unsafe {
            (self.jacobians)(
                model,
                params.as_ptr(),
                t,
                q.as_ptr(),
                qd.as_ptr(),
                qdd.as_ptr(),
                dq.as_mut_ptr(),
                dqd.as_mut_ptr(),
                dqdd.as_mut_ptr(),
            )
        }
    }

    pub(crate) fn energy(
        &self,
        model: &DynamicModel,
        params: &[f64],
        q: &[f64],
        qd: &[f64],
    ) -> f64 {
        self.check(model, params, &[q, qd]);
        // SAFETY: as in `acceleration`.
        unsafe { (self.energy)(model, params.as_ptr(), q.as_ptr(), qd.as_ptr()) }
    }
}
