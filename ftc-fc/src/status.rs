//! What every call returns: one code per way a call can be refused (docs/flight-controller.md
//! states the outputs each leaves).

use crate::blob::BlobError;

/// The result of a call (`octoftc_status` in C; `OCTOFTC_STATUS_OK` is 0).
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Done.
    Ok = 0,
    /// A required pointer is NULL, or the context is not 8-byte aligned.
    Pointer = 1,
    /// A step or a read before a successful init.
    NotInitialised = 2,
    /// The blob is not `OCTOFTC_BLOB_LEN` bytes long (or its length field says otherwise).
    BlobLength = 3,
    /// Not a gains blob (wrong magic).
    BlobMagic = 4,
    /// A gains blob of another layout version.
    BlobVersion = 5,
    /// The blob's checksum does not match: it is corrupted.
    BlobChecksum = 6,
    /// A gain (or the blob's airframe) outside its domain.
    BlobValue = 7,
    /// The airframe given at init fails validation (a mass ≤ 0, Ω_max below hover, …).
    AirframeInvalid = 8,
    /// The gains were designed for another airframe (design digests differ).
    AirframeMismatch = 9,
    /// The controller code is not one of 0–4.
    ControllerCode = 10,
    /// A tunable outside its domain.
    Tunables = 11,
    /// The period is not finite and > 0, or needs more RK4 substeps than the law allows.
    Period = 12,
    /// The time is not finite, or not after the previous successful step's.
    Time = 13,
    /// A measurement is NaN or infinite (`octoftc_last_input` names it).
    MeasurementNotFinite = 14,
    /// A measurement is outside the range the controller accepts (`octoftc_last_input`).
    MeasurementRange = 15,
    /// A reference value is not finite or out of range (`octoftc_last_input`).
    Reference = 16,
    /// The step would have driven the controller's state non-finite; nothing was adopted.
    Diverged = 17,
}

impl Status {
    /// Every status, in code order.
    pub const ALL: [Status; 18] = [
        Status::Ok,
        Status::Pointer,
        Status::NotInitialised,
        Status::BlobLength,
        Status::BlobMagic,
        Status::BlobVersion,
        Status::BlobChecksum,
        Status::BlobValue,
        Status::AirframeInvalid,
        Status::AirframeMismatch,
        Status::ControllerCode,
        Status::Tunables,
        Status::Period,
        Status::Time,
        Status::MeasurementNotFinite,
        Status::MeasurementRange,
        Status::Reference,
        Status::Diverged,
    ];

    /// The C name of the code, NUL-terminated (`octoftc_status_name`).
    pub fn name(self) -> &'static core::ffi::CStr {
        match self {
            Status::Ok => c"OCTOFTC_STATUS_OK",
            Status::Pointer => c"OCTOFTC_STATUS_POINTER",
            Status::NotInitialised => c"OCTOFTC_STATUS_NOT_INITIALISED",
            Status::BlobLength => c"OCTOFTC_STATUS_BLOB_LENGTH",
            Status::BlobMagic => c"OCTOFTC_STATUS_BLOB_MAGIC",
            Status::BlobVersion => c"OCTOFTC_STATUS_BLOB_VERSION",
            Status::BlobChecksum => c"OCTOFTC_STATUS_BLOB_CHECKSUM",
            Status::BlobValue => c"OCTOFTC_STATUS_BLOB_VALUE",
            Status::AirframeInvalid => c"OCTOFTC_STATUS_AIRFRAME_INVALID",
            Status::AirframeMismatch => c"OCTOFTC_STATUS_AIRFRAME_MISMATCH",
            Status::ControllerCode => c"OCTOFTC_STATUS_CONTROLLER_CODE",
            Status::Tunables => c"OCTOFTC_STATUS_TUNABLES",
            Status::Period => c"OCTOFTC_STATUS_PERIOD",
            Status::Time => c"OCTOFTC_STATUS_TIME",
            Status::MeasurementNotFinite => c"OCTOFTC_STATUS_MEASUREMENT_NOT_FINITE",
            Status::MeasurementRange => c"OCTOFTC_STATUS_MEASUREMENT_RANGE",
            Status::Reference => c"OCTOFTC_STATUS_REFERENCE",
            Status::Diverged => c"OCTOFTC_STATUS_DIVERGED",
        }
    }
}

impl From<BlobError> for Status {
    fn from(e: BlobError) -> Self {
        match e {
            BlobError::Length => Status::BlobLength,
            BlobError::Magic => Status::BlobMagic,
            BlobError::Version(_) => Status::BlobVersion,
            BlobError::Checksum => Status::BlobChecksum,
            BlobError::Geometry(_) | BlobError::Invalid(_) => Status::BlobValue,
        }
    }
}
