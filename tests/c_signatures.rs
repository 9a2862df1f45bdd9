//! Every exported fmi2 and fmi3 function has the signature of the standard's
//! fmi2FunctionTypes.h or fmi3FunctionTypes.h, as bindgen translated those headers for the
//! `fmi` crate: this file does not compile otherwise. (fmi2Instantiate and
//! fmi2NewDiscreteStates take structs, whose layout the importer tests check at run time.)

use fmi::fmi2::binding as standard;
use mvms::fmi2::exports as ours;

macro_rules! same_signature {
    ($($function:ident : $type_name:ident),* $(,)?) => {
        #[test]
        fn exported_functions_have_the_standard_signatures() {
            $( let _: standard::$type_name = Some(ours::$function as _); )*
        }
    };
}

same_signature! {
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
    fmi2GetVersion: fmi2GetVersionTYPE,
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
    fmi2FreeInstance: fmi2FreeInstanceTYPE,
    fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    fmi2Terminate: fmi2TerminateTYPE,
    fmi2Reset: fmi2ResetTYPE,
    fmi2GetReal: fmi2GetRealTYPE,
    fmi2GetInteger: fmi2GetIntegerTYPE,
    fmi2GetBoolean: fmi2GetBooleanTYPE,
    fmi2GetString: fmi2GetStringTYPE,
    fmi2SetReal: fmi2SetRealTYPE,
    fmi2SetInteger: fmi2SetIntegerTYPE,
    fmi2SetBoolean: fmi2SetBooleanTYPE,
    fmi2SetString: fmi2SetStringTYPE,
    fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    fmi2DoStep: fmi2DoStepTYPE,
    fmi2CancelStep: fmi2CancelStepTYPE,
    fmi2GetStatus: fmi2GetStatusTYPE,
    fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    fmi2GetStringStatus: fmi2GetStringStatusTYPE,
    fmi2EnterEventMode: fmi2EnterEventModeTYPE,
    fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE,
    fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE,
    fmi2SetTime: fmi2SetTimeTYPE,
    fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE,
    fmi2GetDerivatives: fmi2GetDerivativesTYPE,
    fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE,
    fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE,
    fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE,
}

/// The same for FMI 3.0: all 75 functions of fmi3FunctionTypes.h, the ones the FMU refuses too.
mod fmi3 {
    use fmi::fmi3::binding as standard;
    use mvms::fmi3::exports as ours;

    macro_rules! same_signature {
        ($($function:ident : $type_name:ident),* $(,)?) => {
            #[test]
            fn exported_functions_have_the_standard_signatures() {
                $( let _: standard::$type_name = Some(ours::$function as _); )*
            }
        };
    }

    same_signature! {
    fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE,
    fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE,
    fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE,
    fmi3DoStep: fmi3DoStepTYPE,
    fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE,
    fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE,
    fmi3EnterEventMode: fmi3EnterEventModeTYPE,
    fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE,
    fmi3EnterStepMode: fmi3EnterStepModeTYPE,
    fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE,
    fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE,
    fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE,
    fmi3FreeFMUState: fmi3FreeFMUStateTYPE,
    fmi3FreeInstance: fmi3FreeInstanceTYPE,
    fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE,
    fmi3GetBinary: fmi3GetBinaryTYPE,
    fmi3GetBoolean: fmi3GetBooleanTYPE,
    fmi3GetClock: fmi3GetClockTYPE,
    fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE,
    fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE,
    fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE,
    fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE,
    fmi3GetFMUState: fmi3GetFMUStateTYPE,
    fmi3GetFloat32: fmi3GetFloat32TYPE,
    fmi3GetFloat64: fmi3GetFloat64TYPE,
    fmi3GetInt16: fmi3GetInt16TYPE,
    fmi3GetInt32: fmi3GetInt32TYPE,
    fmi3GetInt64: fmi3GetInt64TYPE,
    fmi3GetInt8: fmi3GetInt8TYPE,
    fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE,
    fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE,
    fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE,
    fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE,
    fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE,
    fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE,
    fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE,
    fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE,
    fmi3GetShiftFraction: fmi3GetShiftFractionTYPE,
    fmi3GetString: fmi3GetStringTYPE,
    fmi3GetUInt16: fmi3GetUInt16TYPE,
    fmi3GetUInt32: fmi3GetUInt32TYPE,
    fmi3GetUInt64: fmi3GetUInt64TYPE,
    fmi3GetUInt8: fmi3GetUInt8TYPE,
    fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE,
    fmi3GetVersion: fmi3GetVersionTYPE,
    fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE,
    fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE,
    fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE,
    fmi3Reset: fmi3ResetTYPE,
    fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE,
    fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE,
    fmi3SetBinary: fmi3SetBinaryTYPE,
    fmi3SetBoolean: fmi3SetBooleanTYPE,
    fmi3SetClock: fmi3SetClockTYPE,
    fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE,
    fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE,
    fmi3SetFMUState: fmi3SetFMUStateTYPE,
    fmi3SetFloat32: fmi3SetFloat32TYPE,
    fmi3SetFloat64: fmi3SetFloat64TYPE,
    fmi3SetInt16: fmi3SetInt16TYPE,
    fmi3SetInt32: fmi3SetInt32TYPE,
    fmi3SetInt64: fmi3SetInt64TYPE,
    fmi3SetInt8: fmi3SetInt8TYPE,
    fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE,
    fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE,
    fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE,
    fmi3SetShiftFraction: fmi3SetShiftFractionTYPE,
    fmi3SetString: fmi3SetStringTYPE,
    fmi3SetTime: fmi3SetTimeTYPE,
    fmi3SetUInt16: fmi3SetUInt16TYPE,
    fmi3SetUInt32: fmi3SetUInt32TYPE,
    fmi3SetUInt64: fmi3SetUInt64TYPE,
    fmi3SetUInt8: fmi3SetUInt8TYPE,
    fmi3Terminate: fmi3TerminateTYPE,
    fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE,
    }
}
