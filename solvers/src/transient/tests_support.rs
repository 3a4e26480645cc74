//! Models and observers shared by the transient tests.

use super::*;

/// A point mass of 2 kg on a cubic spring f = 50u + k₃u³ from u = 0.3 m at rest.
pub struct Duffing {
    model: fe_core::Model,
    dofs: fe_core::DofMap,
}

#[derive(Debug)]
struct Mass(fe_core::NodeDof, f64);
impl fe_core::Element for Mass {
    fn kind(&self) -> &'static str {
        "mass"
    }
    fn dofs(&self) -> &[fe_core::NodeDof] {
        std::slice::from_ref(&self.0)
    }
    fn stiffness(&self, _: MatMut<'_, f64>) {}
    fn mass(&self, mut out: MatMut<'_, f64>) {
        out[(0, 0)] = self.1;
    }
}

#[derive(Debug)]
struct Cubic(fe_core::NodeDof, f64, f64);
impl fe_core::Element for Cubic {
    fn kind(&self) -> &'static str {
        "cubic spring"
    }
    fn dofs(&self) -> &[fe_core::NodeDof] {
        std::slice::from_ref(&self.0)
    }
    fn stiffness(&self, mut out: MatMut<'_, f64>) {
        out[(0, 0)] = self.1;
    }
    fn internal_force(&self, s: &fe_core::ElementState, out: &mut [f64]) {
        out[0] = self.1 * s.u[0] + self.2 * s.u[0].powi(3);
    }
    fn tangent(&self, s: &fe_core::ElementState, mut out: MatMut<'_, f64>) {
        out[(0, 0)] = self.1 + 3.0 * self.2 * s.u[0] * s.u[0];
    }
    fn is_linear(&self) -> bool {
        false
    }
}

/// Records every state; its only state for a checkpoint is the count of steps seen.
pub struct States(pub Vec<Vec<f64>>);
impl StepObserver for States {
    fn observe(
        &mut self,
        _s: usize,
        _t: f64,
        u: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<(), String> {
        self.0.push([u, v, a].concat());
        Ok(())
    }
    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        w.usize(self.0.len());
        Ok(())
    }
    fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        let n = r.usize()?;
        self.0.truncate(n);
        Ok(())
    }
}

/// No load.
pub struct NoLoad;
impl LoadHistory for NoLoad {
    fn load_into(&mut self, _t: f64, f: &mut [f64]) {
        f.fill(0.0);
    }
}

impl Duffing {
    pub fn new(k3: f64) -> Self {
        let mut model = fe_core::Model::default();
        let node = model.add_node(0.0, 0.0);
        let d = fe_core::NodeDof::new(node, fe_core::Dof::Uz);
        model.add_element(Box::new(Mass(d, 2.0)));
        model.add_element(Box::new(Cubic(d, 50.0, k3)));
        let dofs = fe_core::DofMap::build(&model).unwrap();
        Self { model, dofs }
    }

    /// Newmark (¼, ½) with Newton (1e-12, at most `max_iter` iterations), the states
    /// (u, v, a) recorded into `states`.
    pub fn run(
        &self,
        (grid, max_iter): (TimeGrid, usize),
        states: &mut States,
        hooks: Hooks,
    ) -> Result<usize, TransientError> {
        let asm = fe_core::Assembler::new(&self.model, &self.dofs).unwrap();
        let k = asm.assemble(&self.model, fe_core::Coeffs::STIFFNESS);
        let m = asm.assemble(&self.model, fe_core::Coeffs::MASS);
        let c = asm.assemble(&self.model, fe_core::Coeffs::DAMPING);
        let nl = Nonlinear {
            model: &self.model,
            asm: &asm,
            tol: 1e-12,
            max_iter,
        };
        let sys = System {
            k: &k,
            m: &m,
            c: &c,
            nonlinear: Some(nl),
            elementwise: None,
        };
        let p = AlphaParams::newmark(0.25, 0.5);
        integrate_coupled(sys, p, grid, (&[0.3], &[0.0]), &mut NoLoad, states, hooks)
    }
}
