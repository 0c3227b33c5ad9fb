//! [`SceneKernel`]: the immersed-boundary transfer kernel chosen at run time (`ibm.kernel`). One `match` per
//! stencil build; the stencil loops of [`ibm_mls::Ibm`] stay the same.

use crate::config::KernelKind;
use ibm_mls::{
    GridShape, IbmError, Kernel, MlsCubic, MlsExponential, Peskin4, Pt2, Roma3, Stencil,
    StencilGradient,
};

/// One of ibm-mls's kernels, selected by [`KernelKind`].
#[derive(Debug, Clone, Copy)]
pub enum SceneKernel {
    /// MLS, exponential weight.
    MlsExponential(MlsExponential),
    /// MLS, cubic-spline weight.
    MlsCubicSpline(MlsCubic),
    /// Roma 3-point.
    Roma3(Roma3),
    /// Peskin 4-point.
    Peskin4(Peskin4),
}

impl SceneKernel {
    /// The kernel named by the configuration, with ibm-mls's default parameters.
    pub fn new(kind: KernelKind) -> Self {
        match kind {
            KernelKind::MlsExponential => Self::MlsExponential(MlsExponential::default()),
            KernelKind::MlsCubicSpline => Self::MlsCubicSpline(MlsCubic::default()),
            KernelKind::Roma3 => Self::Roma3(Roma3),
            KernelKind::Peskin4 => Self::Peskin4(Peskin4),
        }
    }
}

impl Kernel for SceneKernel {
    const NAME: &'static str = "scene kernel (ibm.kernel)";
    /// The widest support of the four (Peskin 4-point), so the grid check covers any choice.
    const WIDTH: usize = 4;

    fn build(
        &self,
        index: usize,
        x: Pt2,
        shape: &GridShape,
        out: &mut Stencil,
        grad: Option<&mut StencilGradient>,
    ) -> Result<(), IbmError> {
        match self {
            Self::MlsExponential(k) => k.build(index, x, shape, out, grad),
            Self::MlsCubicSpline(k) => k.build(index, x, shape, out, grad),
            Self::Roma3(k) => k.build(index, x, shape, out, grad),
            Self::Peskin4(k) => k.build(index, x, shape, out, grad),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_choice_builds_the_stencil_of_its_kernel() {
        let shape = GridShape {
            nx: 20,
            ny: 12,
            periodic_x: false,
            periodic_y: false,
        };
        let x = Pt2::new(7.3, 4.6);
        let check = |k: SceneKernel, direct: &dyn Fn(&mut Stencil)| {
            let (mut a, mut b) = (Stencil::default(), Stencil::default());
            k.build(0, x, &shape, &mut a, None).unwrap();
            direct(&mut b);
            assert_eq!(a.len(), b.len(), "{k:?}: support size");
            for ((ka, pa), (kb, pb)) in a.iter().zip(b.iter()) {
                assert_eq!((ka, pa), (kb, pb), "{k:?}: same nodes and weights");
            }
        };
        check(SceneKernel::new(KernelKind::MlsExponential), &|s| {
            MlsExponential::default()
                .build(0, x, &shape, s, None)
                .unwrap()
        });
        check(SceneKernel::new(KernelKind::MlsCubicSpline), &|s| {
            MlsCubic::default().build(0, x, &shape, s, None).unwrap()
        });
        check(SceneKernel::new(KernelKind::Roma3), &|s| {
            Roma3.build(0, x, &shape, s, None).unwrap()
        });
        check(SceneKernel::new(KernelKind::Peskin4), &|s| {
            Peskin4.build(0, x, &shape, s, None).unwrap()
        });
    }
}
