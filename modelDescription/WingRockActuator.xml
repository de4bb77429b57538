<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="WingRockActuator" guid="{6f1c2a4e-9b3d-4e57-8a23-e916ee71b834}" description="Roll-control actuator: first-order lag with rate and position limits, u&apos; = clamp((sat(u_cmd) - u)/tau, -rate_max, rate_max)" author="the wingrock-fmu developers" version="0.1.0" copyright="Copyright (c) the wingrock-fmu developers" license="MIT OR Apache-2.0" generationTool="wingrock-fmu fmi-layer 0.1.0" generationDateAndTime="2026-12-14T00:00:00Z" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="WingRockActuator" needsExecutionTool="false" completedIntegratorStepNotNeeded="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="WingRockActuator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="rad/s3">
      <BaseUnit s="-3" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages returned with status fmi2Warning"/>
    <Category name="logStatusError" description="Messages returned with status fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages returned with status fmi2Fatal (always logged)"/>
    <Category name="logAll" description="All messages, including call traces"/>
    <Category name="logEvents" description="State-machine transitions and step results"/>
    <Category name="logStatusDiscard" description="Messages returned with status fmi2Discard"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" tolerance="1e-9" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="5" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="u" valueReference="0" description="Applied roll acceleration, the plant&apos;s input u (the actuator&apos;s continuous state)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="u_cmd" valueReference="10" description="Commanded roll acceleration (the controller&apos;s u), held over the step" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="der(u)" valueReference="1" description="Rate of the applied u: clamp((sat(u_cmd) - u)/tau, -rate_max, rate_max), sat clipping to +-u_max" causality="local" variability="continuous">
      <Real unit="rad/s3" derivative="2"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="tau" valueReference="20" description="Time constant of the first-order lag from the clipped command to the applied u" causality="parameter" variability="tunable">
      <Real unit="s" min="5e-324" start="0.02"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="rate_max" valueReference="21" description="Rate limit on |du/dt| of the applied roll acceleration" causality="parameter" variability="tunable">
      <Real unit="rad/s3" min="5e-324" start="80"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="u_max" valueReference="22" description="Position limit: the command is clipped to [-u_max, u_max] before the lag" causality="parameter" variability="tunable">
      <Real unit="rad/s2" min="5e-324" start="20"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="u0" valueReference="23" description="Initial applied roll acceleration; must lie in [-u_max, u_max]" causality="parameter" variability="fixed">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="2"/>
    </Outputs>
    <Derivatives>
      <Unknown index="4" dependencies="2 3"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="2" dependencies="8"/>
      <Unknown index="4" dependencies="3 5 6 7 8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
