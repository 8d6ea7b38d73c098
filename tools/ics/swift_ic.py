#!/usr/bin/python3
"""Write SWIFT / Gadget "type 3" HDF5 initial conditions (gas only, PartType0).

Layout (mimics the shared SWIFT IC /work/shared/data/swift-sod3d/sod3d_n160_ic.hdf5):
  /Header     BoxSize (3 x f64), NumPart_Total (6 x u32), NumPart_Total_HighWord (6 x u32),
              NumPart_ThisFile (6 x u64), MassTable (6 x f64, zeros), Flag_Entropy_ICs (i32),
              NumFilesPerSnapshot (i32, 1), Dimension (i32), Time (f64, 0)
  /PartType0  Coordinates, Velocities (N x 3 f64; unused components zero for dim < 3),
              Masses, SmoothingLength, InternalEnergy (N f64), ParticleIDs (N u64)
  /Units      the five "Unit ... in cgs (U_X)" attributes, all 1.0
SmoothingLength is in SWIFT's convention (kernel support H = gamma_K h).
With flag_entropy=1 the InternalEnergy column holds the entropic function A instead of u.
"""
import h5py
import numpy as np

UNIT_NAMES = ("Unit mass in cgs (U_M)", "Unit length in cgs (U_L)", "Unit time in cgs (U_t)",
              "Unit current in cgs (U_I)", "Unit temperature in cgs (U_T)")


def _column(a, n, name):
    a = np.asarray(a, dtype=np.float64)
    if a.ndim == 0:
        a = np.full(n, float(a))
    if a.shape != (n,):
        raise ValueError(f"{name}: expected shape ({n},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: non-finite values")
    return a


def _vectors(a, n, dim, name):
    a = np.asarray(a, dtype=np.float64)
    if a.ndim == 1 and dim == 1:
        a = a[:, None]
    if a.ndim != 2 or a.shape[0] != n or a.shape[1] not in (dim, 3):
        raise ValueError(f"{name}: expected shape ({n}, {dim}) or ({n}, 3), got {a.shape}")
    out = np.zeros((n, 3))
    out[:, :dim] = a[:, :dim]
    if a.shape[1] == 3 and dim < 3 and np.any(a[:, dim:] != 0):
        raise ValueError(f"{name}: non-zero components beyond dimension {dim}")
    if not np.all(np.isfinite(out)):
        raise ValueError(f"{name}: non-finite values")
    return out


def write_ic(path, pos, vel, mass, h, u, ids, box, dim, flag_entropy=0):
    """Write an IC file. pos/vel: (N, dim) or (N, 3); mass/h/u: (N,) or scalars;
    ids: (N,) integers or None for 1..N; box: scalar or 3 numbers (use 1 for unused axes)."""
    if dim not in (1, 2, 3):
        raise ValueError(f"dim must be 1, 2 or 3, got {dim}")
    pos = np.asarray(pos, dtype=np.float64)
    n = pos.shape[0]
    if n == 0:
        raise ValueError("no particles")
    pos = _vectors(pos, n, dim, "Coordinates")
    vel = _vectors(vel, n, dim, "Velocities")
    mass = _column(mass, n, "Masses")
    h = _column(h, n, "SmoothingLength")
    u = _column(u, n, "InternalEnergy")
    ids = np.arange(1, n + 1, dtype=np.uint64) if ids is None else np.asarray(ids, dtype=np.uint64)
    if ids.shape != (n,) or len(np.unique(ids)) != n:
        raise ValueError("ParticleIDs: need N unique ids")
    box = np.broadcast_to(np.asarray(box, dtype=np.float64), (3,)).copy()
    if np.any(box <= 0):
        raise ValueError(f"BoxSize must be positive, got {box}")
    if np.any(pos < 0) or np.any(pos[:, :dim] >= box[:dim]):
        raise ValueError("Coordinates outside [0, BoxSize)")
    if np.any(mass <= 0) or np.any(h <= 0) or np.any(u <= 0):
        raise ValueError("Masses, SmoothingLength and InternalEnergy must be positive")

    counts = np.array([n, 0, 0, 0, 0, 0], dtype=np.uint64)
    with h5py.File(path, "w") as f:
        hd = f.create_group("Header")
        hd.attrs["BoxSize"] = box
        hd.attrs["NumPart_Total"] = (counts & 0xFFFFFFFF).astype(np.uint32)
        hd.attrs["NumPart_Total_HighWord"] = (counts >> 32).astype(np.uint32)
        hd.attrs["NumPart_ThisFile"] = counts
        hd.attrs["MassTable"] = np.zeros(6)
        hd.attrs["Flag_Entropy_ICs"] = np.int32(flag_entropy)
        hd.attrs["NumFilesPerSnapshot"] = np.int32(1)
        hd.attrs["Dimension"] = np.int32(dim)
        hd.attrs["Time"] = np.float64(0.0)
        un = f.create_group("Units")
        for name in UNIT_NAMES:
            un.attrs[name] = np.float64(1.0)
        g = f.create_group("PartType0")
        g.create_dataset("Coordinates", data=pos)
        g.create_dataset("Velocities", data=vel)
        g.create_dataset("Masses", data=mass)
        g.create_dataset("SmoothingLength", data=h)
        g.create_dataset("InternalEnergy", data=u)
        g.create_dataset("ParticleIDs", data=ids)
    return n
