<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ParaView's UniformGridVolumeRepresentation (every property of the "Volume" type:
         LookupTable, ScalarOpacityFunction, Shade, UseCropping, ...) drawn by
         vtkFusionVolumeMapper, plus the second model's transfer functions. -->
    <!-- The tag names the client-side class vtkSMFusionVolumeRepresentationProxy, which
         colours by A's array and sets B's transfer functions when the type is picked. -->
    <FusionVolumeRepresentationProxy name="FusionVolumeRepresentation"
                         class="vtkFusionVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UniformGridVolumeRepresentation">
      <Documentation
        long_help="Fused volume rendering of InformationFusion's output (SPEC section 8): each sample classifies model A and model B with their own transfer functions and mixes them by the fusion weight."
        short_help="Volume rendering of two fused models.">
        The "Fusion Volume" representation type of image data: a ray caster that, at
        each sample, interpolates model A, model B and the fusion weight w (the Source
        array, 0 = A, 1 = B) trilinearly, classifies A with the representation's
        LookupTable and ScalarOpacityFunction and B with LookupTableB and
        ScalarOpacityFunctionB, mixes (1-w) A + w B and composites front to back.
        It draws as soon as it is picked: with no colour array chosen, picking it colours
        by A's array (FusionArrayA, else the field data string ArrayA), as the "Volume"
        type colours by the first point array, so that LookupTable and
        ScalarOpacityFunction are ParaView's transfer functions of A's array, rescaled to
        its range; and an unset LookupTableB or ScalarOpacityFunctionB becomes ParaView's
        transfer function of B's array, rescaled to B's range. With the colour array
        cleared afterwards, A is drawn with a grey ramp and a linear opacity ramp over
        A's range. Colouring by another array than A's classifies A with that array's
        transfer functions (a warning says so). Shading (Shade, Ambient, Diffuse,
        Specular, SpecularPower) and cropping (UseCropping with CroppingOrigin and
        CroppingScale: only the box's inside is drawn) are the "Volume" type's properties.
        Interactive renders (a mouse drag) use the FusionInteractive* settings. In Python:
        rep.SetRepresentationType('Fusion Volume') is enough; to choose B's maps
        yourself: rep.LookupTableB = GetColorTransferFunction('MR_T1');
        rep.ScalarOpacityFunctionB = GetOpacityTransferFunction('MR_T1').
      </Documentation>

      <StringVectorProperty name="FusionArrayA" command="SetArrayNameA"
        number_of_elements="1" default_values="" panel_visibility="advanced">
        <Documentation>Point array of model A. Empty (default): the input's field data
          string ArrayA, which InformationFusion writes, so nothing needs setting on its
          output.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="FusionArrayB" command="SetArrayNameB"
        number_of_elements="1" default_values="" panel_visibility="advanced">
        <Documentation>Point array of model B. Empty (default): the input's field data
          string ArrayB, which InformationFusion writes.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="FusionWeightArray" command="SetWeightArrayName"
        number_of_elements="1" default_values="Source" panel_visibility="advanced">
        <Documentation>Point array of the fusion weight w: 0 shows A, 1 shows B, values
          between mix the two classified models (default Source, InformationFusion's
          choice per voxel). An empty value means Source.</Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="FusionColorMode" command="SetColorMode"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Transfer Functions"/>
          <Entry value="1" text="Red-Green"/>
          <Entry value="2" text="Grey"/>
        </EnumerationDomain>
        <Documentation>Where each model's colour comes from. Transfer Functions (default):
          A's from LookupTable, B's from LookupTableB. Red-Green: A in a red scale and B
          in a green scale of the intensity over each colour transfer function's range
          (the thesis's figures). Grey: both in a grey scale. Opacity always comes from
          ScalarOpacityFunction (A) and ScalarOpacityFunctionB (B).</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="FusionRenderPath" command="SetRenderPath"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="CPU"/>
          <Entry value="1" text="GPU (OpenGL)"/>
        </EnumerationDomain>
        <Documentation>Where the rays are cast. CPU (default): InfoFusion's ray caster,
          identical for any thread count, the pictures of the regression baselines. GPU
          (OpenGL): VTK's GPU ray caster with a shader doing the same mix of the two
          classified models, within the baselines' tolerance of the CPU picture; it keeps
          a texture of 8 bytes a voxel on the graphics card, and interactive renders adapt
          the image sample distance but do not use the coarse level. A piece of a
          distributed image is always cast on the CPU, and so is every frame of a graphics
          context that cannot run VTK's GPU ray caster (with a warning).</Documentation>
      </IntVectorProperty>

      <ProxyProperty name="LookupTableB" command="SetLookupTableB">
        <ProxyGroupDomain name="groups">
          <Group name="transfer_functions"/>
        </ProxyGroupDomain>
        <Documentation>Colour transfer function of model B (component 1 of the volume
          property). Picking Fusion Volume sets it, when unset, to ParaView's one for B's
          array (GetColorTransferFunction('MR_T1'), the one the colour map editor edits
          while colouring by MR_T1), rescaled to B's range and locked there
          (AutomaticRescaleRangeMode Never: ParaView's automatic rescale would give it the
          range of A, the array the fused volume is coloured by). The panel's Model B
          button opens it in a colour map editor. Set another one yourself
          (rep.LookupTableB = ...) and rescale it with RescaleTransferFunction. Unset
          (None): a grey ramp from black at B's minimum to white at its
          maximum.</Documentation>
      </ProxyProperty>
      <ProxyProperty name="ScalarOpacityFunctionB" command="SetScalarOpacityFunctionB">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions"/>
        </ProxyGroupDomain>
        <Documentation>Opacity transfer function of model B. Picking Fusion Volume sets
          it, when unset, to ParaView's one for B's array
          (GetOpacityTransferFunction('MR_T1'), the opacity of B's colour map), rescaled
          to B's range. Its unit distance is the representation's
          ScalarOpacityUnitDistance, as for A. Unset (None): opacity rising linearly from
          0 at B's minimum to 1 at its maximum.</Documentation>
      </ProxyProperty>

      <DoubleVectorProperty name="FusionSampleDistance" command="SetSampleDistance"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Distance between samples along a ray, in world units (mm for
          medical images). 0 (default): half the smallest voxel spacing. The opacity is
          corrected for the distance, so it changes the smoothness, not the
          brightness.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FusionImageSampleDistance" command="SetImageSampleDistance"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="16"/>
        <Documentation>One ray per N x N screen pixels in still renders (1, default:
          every pixel); the image is stretched to the volume's screen
          rectangle.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FusionInteractiveImageSampleDistance"
        command="SetInteractiveImageSampleDistance" number_of_elements="1" default_values="2"
        panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="16"/>
        <Documentation>One ray per N x N pixels during interactive renders (a mouse drag
          in the view), default 2, so the view follows the mouse; the finest, when
          FusionInteractiveFrameRate adapts it. The still render at the end uses
          FusionImageSampleDistance.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="FusionInteractiveSampleDistanceFactor"
        command="SetInteractiveSampleDistanceFactor" number_of_elements="1" default_values="2"
        panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="16"/>
        <Documentation>During interactive renders the ray step is this many times the
          still one (1 to 16, default 2).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FusionInteractiveUpdateRateThreshold"
        command="SetInteractiveUpdateRateThreshold" number_of_elements="1" default_values="1"
        panel_visibility="advanced">
        <Documentation>A render is interactive when the render window's desired update
          rate exceeds this many frames per second. ParaView asks 5 for interactive and
          0.002 for still renders, so the default 1 separates them.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FusionForceInteractive" command="SetForceInteractive"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Render every frame with the interactive settings (a coarse preview
          of a large volume). Default off.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="FusionInteractiveFrameRate" command="SetInteractiveFrameRate"
        number_of_elements="1" default_values="10" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Frames a second that interactive renders aim at (default 10): each
          interactive frame's image sample distance is adapted from the last one's time,
          between FusionInteractiveImageSampleDistance and 8 pixels. 0 keeps
          FusionInteractiveImageSampleDistance fixed. Still renders are never
          adapted.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FusionInteractiveCoarseLevel" command="SetInteractiveCoarseLevel"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Interactive renders cast their rays through a coarser level of the
          volume (half the points along each axis, built once, on the first interactive
          render after the data changed; 1/8 of the ray caster's copy in memory). Default
          on; not in distributed rendering. Still renders always use the full
          volume.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FusionJittering" command="SetJittering"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Start each ray a pixel-hashed fraction of a sample step late (default
          on), so that the regular sample lattice draws no rings on sharp surfaces. The
          offsets are fixed per pixel: the image does not flicker and is the same for any
          number of threads. Off samples exactly where VTK's CPU ray caster does.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FusionNumberOfThreads" command="SetNumberOfThreads"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="256"/>
        <Documentation>Threads of the ray caster; 0 (default): INFOFUSION_NUM_THREADS or
          the number of cores. The image is identical for any number.</Documentation>
      </IntVectorProperty>

      <IdTypeVectorProperty name="FusionLastRayCount" command="GetLastRayCount"
        information_only="1"
        panel_visibility="information">
        <Documentation>Rays the last render cast (the screen pixels the volume covers,
          divided by the image sample distance squared).</Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="FusionLastHitRayCount" command="GetLastHitRayCount"
        information_only="1"
        panel_visibility="information">
        <Documentation>Of the last render's rays, those that met this process's (cropped)
          data: in distributed rendering, this rank's piece.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="FusionLastRayCastSeconds" command="GetLastRayCastSeconds"
        information_only="1"
        panel_visibility="information">
        <Documentation>Seconds the last render spent casting rays.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FusionLastImageSampleDistance"
        command="GetLastImageSampleDistance" information_only="1"
        panel_visibility="information">
        <Documentation>The image sample distance (pixels a ray) of the last
          render.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="FusionLastUsedCoarseLevel" command="GetLastUsedCoarseLevel"
        information_only="1"
        panel_visibility="information">
        <Documentation>1 when the last render's rays went through the coarser
          level.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FusionLastUsedGPU" command="GetLastUsedGPU"
        information_only="1"
        panel_visibility="information">
        <Documentation>1 when the last render went through the GPU path (FusionRenderPath
          GPU, a whole image and a context that runs VTK's GPU ray caster).</Documentation>
      </IntVectorProperty>
    </FusionVolumeRepresentationProxy>

    <!-- Adds "Fusion Volume" to the representation types of image data. -->
    <Extension name="UniformGridRepresentation">
      <Documentation>Adds the Fusion Volume representation type to image
        data.</Documentation>
      <RepresentationType subproxy="FusionVolumeRepresentation" text="Fusion Volume"/>
      <SubProxy>
        <Proxy name="FusionVolumeRepresentation" proxygroup="representations"
          proxyname="FusionVolumeRepresentation"/>
        <!-- One LookupTable, Shade, UseCropping, ... for "Volume" and "Fusion Volume". -->
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
        </ShareProperties>
        <ExposedProperties>
          <!-- B's colour map and opacity: InfoFusionWorkspace's group widget (a button
               that opens ParaView's colour map editor on them); without that GUI plugin,
               ParaView's own widgets. -->
          <PropertyGroup label="Fusion Volume: Model B" panel_widget="InfoFusionModelB">
            <Property name="LookupTableB"/>
            <Property name="ScalarOpacityFunctionB"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Fusion Volume"/>
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Fusion Volume">
            <Property name="FusionColorMode"/>
            <Property name="FusionRenderPath"/>
            <Property name="FusionArrayA"/>
            <Property name="FusionArrayB"/>
            <Property name="FusionWeightArray"/>
            <Property name="FusionSampleDistance"/>
            <Property name="FusionImageSampleDistance"/>
            <Property name="FusionInteractiveImageSampleDistance"/>
            <Property name="FusionInteractiveSampleDistanceFactor"/>
            <Property name="FusionInteractiveUpdateRateThreshold"/>
            <Property name="FusionForceInteractive"/>
            <Property name="FusionInteractiveFrameRate"/>
            <Property name="FusionInteractiveCoarseLevel"/>
            <Property name="FusionJittering"/>
            <Property name="FusionNumberOfThreads"/>
            <Property name="FusionLastRayCount"/>
            <Property name="FusionLastHitRayCount"/>
            <Property name="FusionLastRayCastSeconds"/>
            <Property name="FusionLastImageSampleDistance"/>
            <Property name="FusionLastUsedCoarseLevel"/>
            <Property name="FusionLastUsedGPU"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Fusion Volume"/>
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
      <!-- The "Volume" type's shading and cropping widgets under "Fusion Volume" too. The
           panel shows a property in the last group that holds it, so these groups (same
           labels, same properties, later than ParaView's) replace ParaView's groups of
           UniformGridRepresentation (views_and_representations.xml), whose decorators
           show them for "Volume" and "NVIDIA IndeX" only. The other properties of
           ParaView's "Volume Rendering" group (2-D transfer functions, blend modes,
           isosurfaces, ...) are not the fused mapper's and stay "Volume" only. -->
      <PropertyGroup label="Volume Rendering">
        <Property name="ScalarOpacityUnitDistance"/>
        <Property name="ScalarOpacityFunction"/>
        <Property name="Shade"/>
        <Property name="UseCropping"/>
        <Hints>
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="or">
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Volume"/>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="NVIDIA IndeX"/>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Fusion Volume"/>
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
      </PropertyGroup>
      <PropertyGroup label="Cropping Parameters" panel_widget="InteractiveBox">
        <Property function="Position" name="CroppingOrigin"/>
        <Property function="Scale" name="CroppingScale"/>
        <Property function="Input" name="DummyInput"/>
        <Hints>
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="and">
              <Expression type="or">
                <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                  property="Representation" value="Volume"/>
                <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                  property="Representation" value="NVIDIA IndeX"/>
                <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                  property="Representation" value="Fusion Volume"/>
              </Expression>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="UseCropping" value="1"/>
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
      </PropertyGroup>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
