//! A small config in the authors' format: one EA layer surveying a 10 × 8 grid with two UAVs.
//! Tests derive their cases from it by replacing one element.

pub const SMALL: &str = r#"<?xml version="1.0"?>
<UAVSim>
  <configuration>
    <learningAlgorithm>EA1+1</learningAlgorithm>
    <isComplementaryLearningEnabled>false</isComplementaryLearningEnabled>
    <mutatePairsInsteadOfPolicy>true</mutatePairsInsteadOfPolicy>
    <numberOfRuns>3</numberOfRuns>
  </configuration>
  <layer id="0">
    <displayName>Survey</displayName>
    <subtask>visitedCoordinates</subtask>
    <numberOfGenerations>20</numberOfGenerations>
    <numberOfTimesteps>50</numberOfTimesteps>
    <numberOfSimulationsPerEvaluation>1</numberOfSimulationsPerEvaluation>
    <colSize>10</colSize>
    <rowSize>8</rowSize>
    <mutationRate>.25</mutationRate>
    <eGreedy>-1</eGreedy>
    <uav id="A">
      <policyIndex>0</policyIndex>
      <grounded>true</grounded>
      <xUpperBound>0</xUpperBound><xLowerBound>0</xLowerBound>
      <yUpperBound>0</yUpperBound><yLowerBound>0</yLowerBound>
      <zUpperBound>0</zUpperBound><zLowerBound>0</zLowerBound>
      <speed>1</speed>
      <fuel>100</fuel><maxFuelLevel>100</maxFuelLevel><refuelRate>10</refuelRate><deplitionRate>1</deplitionRate>
    </uav>
    <uav id="B">
      <policyIndex>1</policyIndex>
      <grounded>true</grounded>
      <xUpperBound>9</xUpperBound><xLowerBound>9</xLowerBound>
      <yUpperBound>7</yUpperBound><yLowerBound>7</yLowerBound>
      <zUpperBound>0</zUpperBound><zLowerBound>0</zLowerBound>
      <speed>1</speed>
      <fuel>100</fuel><maxFuelLevel>100</maxFuelLevel><refuelRate>10</refuelRate><deplitionRate>1</deplitionRate>
    </uav>
  </layer>
</UAVSim>
"#;
