set terminal svg size 900,520 dynamic font 'sans,12'
set output 'docs/figures/figure5.svg'
set title "Figure 5: NG-GD with the force limit and without"
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key bottom right
set grid
set style fill transparent solid 0.2 noborder
plot 'docs/figures/figure5.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, 'docs/figures/figure5.dat' index 0 using 1:2 with lines lw 2 lc 1 title 'table3-enac-gd-0.01', \
     'docs/figures/figure5.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, 'docs/figures/figure5.dat' index 1 using 1:2 with lines lw 2 lc 2 title 'figure5-enac-gd-unbounded'
